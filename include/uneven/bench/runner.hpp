#pragma once
/// `uneven bench`: a scenario's pairs through every variant, one flushed row per finished pair,
/// resumable and shardable (CONTRACT.md sections 3, 6, 7, 9), and `uneven merge`.
#include <string>
#include <vector>

namespace uneven::bench {

struct BenchOptions {
  std::string scenario;
  std::string config_file;        ///< --config
  std::vector<std::string> sets;  ///< --set
  std::string out;                ///< empty: results/runs/<scenario>-<timestamp>
  int jobs = -1;                  ///< -1: bench.jobs
  int pairs = -1;                 ///< --pairs N: the count of random pairs (-1: the scenario's)
  bool resume = false;
  int shard_index = 1, shard_count = 1;  ///< --shard K/N
  bool save_trajectories = false;        ///< also tracking logs and map.ply (the base map at yaw 0)
  bool plots = false;                    ///< implies save_trajectories; runs scripts/plot_run.py
  std::string ompl_log;                  ///< also write the run as an OMPL benchmark log here
  std::string command_line;              ///< for meta.yaml and the resume hint
};

/// Parses "K/N" (1 <= K <= N). Throws InputError.
void parse_shard(const std::string& text, int& k, int& n);

/// Runs the batch. Returns 0 when it completed (whatever the pairs' statuses), 130 after SIGINT
/// (rows in flight finished, summary written, resume command printed). Throws InputError
/// (exit 2) for bad input or a --resume folder with another configuration, RunError (exit 1)
/// when results cannot be written.
int run_bench(const BenchOptions& options);

/// Writes a results folder's rows as an OMPL benchmark log (the format ompl_benchmark_statistics
/// and Planner Arena read): one "planner" per variant, one run per pair, every numeric column of
/// runs.csv as a REAL property, plus time (plan_ms in s), solved (status ok) and status (ENUM).
void write_ompl_log(const std::string& results_dir, const std::string& path);

/// Combines shard folders (same configuration, variants and pairs) into `out` with a
/// recomputed summary. Throws InputError when the folders do not belong together, RunError
/// (exit 1) when the set is incomplete (a shard missing, a member interrupted or unfinished)
/// unless `allow_partial`, which marks the result complete: false.
int run_merge(const std::vector<std::string>& dirs, const std::string& out,
              bool allow_partial = false);

}  // namespace uneven::bench
