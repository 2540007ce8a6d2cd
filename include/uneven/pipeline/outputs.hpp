#pragma once
/// What `uneven plan` and `uneven track` leave behind: the pair chosen from the command line or
/// the scenario, the run folder's files, and the summary lines the command prints.
#include <optional>
#include <string>
#include <vector>

#include "uneven/config/scenario.hpp"
#include "uneven/core/types.hpp"
#include "uneven/pipeline/evaluate.hpp"
#include "uneven/pipeline/world.hpp"

namespace uneven::pipeline {

/// `explicit_pair` (cloud frame, both poses on the map) or the scenario's pair `pair_id`.
/// Throws InputError naming the flag (--start, --goal, --pair) and the map's area otherwise.
PosePair choose_pair(const config::Scenario& scenario, const World& world,
                     const std::optional<PosePair>& explicit_pair, int pair_id);

/// Creates `dir` and writes config.yaml, path.csv, trajectory.csv and tracking.csv (those that
/// exist) and metrics.csv, every pose in the cloud's frame. Throws RunError on I/O failure.
void write_plan_folder(const std::string& dir, const config::Config& config, const World& world,
                       const PairOutcome& outcome);
/// Creates `dir` and writes config.yaml, tracking.csv and metrics.csv.
void write_track_folder(const std::string& dir, const config::Config& config, const World& world,
                        const TrajectoryOutcome& outcome);

/// The summary of one planned pair: pair, status, times, solver, cost, path, trajectory and
/// tracking, one line each.
std::vector<std::string> describe_plan(const PairOutcome& outcome, const config::Config& config);
/// The summary of a tracked external trajectory (`source` names its file).
std::vector<std::string> describe_track(const TrajectoryOutcome& outcome, const std::string& source,
                                        std::size_t samples);

/// Reads a trajectory CSV (t,x,y,yaw in the cloud's frame, CONTRACT.md section 10) and tracks it.
TrajectoryOutcome evaluate_trajectory_file(const World& world, const config::Config& config,
                                           const std::string& path, std::size_t* samples = nullptr);

}  // namespace uneven::pipeline
