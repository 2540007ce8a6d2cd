#pragma once
/// One pair through the whole pipeline: front end, initial guess, back end, dense assessment
/// and tracking. `uneven plan`, `uneven bench` and the benchmark programs all call this.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uneven/backend/optimizer.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/core/types.hpp"
#include "uneven/methods/method.hpp"
#include "uneven/metrics/record.hpp"
#include "uneven/pipeline/world.hpp"
#include "uneven/tracking/track.hpp"

namespace uneven::pipeline {

struct PairOptions {
  std::string variant = "default";  ///< the row's variant name
  double deadline_s = 60.0;         ///< the pair's safety net (planning and tracking), CPU time [s]
  bool keep_outputs = false;        ///< keep the path, the trajectory and the tracking log
};

/// What one evaluation produced: the row, and with keep_outputs the data behind it.
struct PairOutcome {
  metrics::PairRecord record;
  // In the local frame (World::frame() maps them to the cloud's; the metrics writers do).
  Path path;                                ///< the front end's path (when found)
  std::optional<Trajectory> trajectory;     ///< the back end's trajectory (when returned)
  std::vector<backend::DenseSample> dense;  ///< its dense samples, with keep_outputs
  tracking::TrackingResult tracking;        ///< the tracking run (its log only with keep_outputs)
  std::vector<backend::BackendResult::OuterIteration> solver_trace;  ///< with keep_outputs
  int line_search_retries = 0;  ///< backend::BackendResult::line_search_retries
};

/// Plans the pair (given in the cloud's frame, as the row records it; planned in the local frame)
/// on `world` with `method` (made for world.map() and `config`), whose output is densely
/// assessed, and tracks every returned trajectory (also those that did not converge or exceed
/// a limit, so variants compare on the same pairs); `ok` that diverges in tracking becomes
/// tracking_diverged. Never throws for planning outcomes.
PairOutcome evaluate_pair(const World& world, const config::Config& config,
                          const methods::Method& method, const PosePair& pair,
                          const PairOptions& options);

/// The per-pair seed of a run: mixes the configured seed and the pair id.
std::uint64_t pair_seed(const config::Config& config, int pair_id);

/// What tracking an external trajectory produced (`uneven track`).
struct TrajectoryOutcome {
  metrics::PairRecord record;         ///< variant "track", its limits and tracking columns
  backend::Assessment assessment;     ///< the trajectory's limits on the map (local frame)
  tracking::TrackingResult tracking;  ///< with its log
};

/// Tracks a time-stamped trajectory given in the cloud's frame (`source` names it in errors):
/// speed and steering feed-forward by finite differences (CONTRACT.md section 10), the limits
/// assessed on the world's map, the robot of config.tracking.plant. Throws InputError naming
/// `source` when the first sample lies off the map.
TrajectoryOutcome evaluate_trajectory(const World& world, const config::Config& config,
                                      const std::vector<TimedPose>& poses,
                                      const std::string& source);

}  // namespace uneven::pipeline
