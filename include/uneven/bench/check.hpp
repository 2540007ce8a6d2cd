#pragma once
/// `uneven check`: the regression gate of a results folder's summary against thresholds.
#include <string>

namespace uneven::bench {

struct CheckOutcome {
  int passed = 0, failed = 0;
  std::string table;           ///< printable report, one line per threshold
  bool complete = true;        ///< the folder covers every pair (meta.yaml)
  std::string why_incomplete;  ///< otherwise, what is missing
};

/// Compares a results folder's summary.csv (and runs.csv for `rows:` thresholds) with a
/// thresholds YAML: `METRIC: {min: X}` / `{max: X}` (or ratio bounds) for every variant, `variants:
/// {NAME: {METRIC: ...}}` for one, `rows: {COLUMN: {...}}` for every row that has the column.
/// Throws InputError for unknown metrics or variants and malformed files, and RunError (exit 1)
/// for a folder that is incomplete (interrupted, unfinished, one shard, a partial merge) unless
/// `allow_partial`.
/// `baseline_dir`: a results folder (or summary.csv) that `{min_ratio: R}` / `{max_ratio: R}`
/// bounds compare with, variant by variant (value / baseline).
CheckOutcome check_results(const std::string& results, const std::string& thresholds_path,
                           bool allow_partial = false, const std::string& baseline_dir = "");

}  // namespace uneven::bench
