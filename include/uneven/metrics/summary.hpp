#pragma once
/// Per-variant summaries of runs.csv (the paper's Table II, one row per configuration;
/// CONTRACT.md section 7), and the CSV tables they are read from and written as.
#include <string>
#include <vector>

#include "uneven/metrics/record.hpp"

namespace uneven::metrics {

/// One summary row per variant, in `variants` order (variants without rows get zero counts).
/// Timings, kappa, duration and length over ok rows; plan_ms_mean_all over rows that reached the
/// planner;
/// tracking error over tracked rows (its mean with a seeded 95 % bootstrap interval,
/// tracking_error_mean_ci_lo_m / _hi_m); *_common over the pairs every variant tracked;
/// max_rel_violation_max over rows with a trajectory; track_ms_mean and the median real-time
/// factor of the tracking simulation ((duration + settle_s) / track time) over tracked rows.
/// Each variant is compared with its baseline (`baselines[i]`, empty or absent: the first
/// variant; the `baseline` column, empty on the baseline's own row) pair by pair
/// on tracking error, plan time and kappa (paired_metric_names()): over the pairs both have the
/// value for, the mean difference and the ratio of means, each with a seeded 95 % bootstrap
/// interval, and the share of pairs where the variant's value is larger (columns
/// METRIC_paired_pairs, _diff_mean, _diff_ci_lo, _diff_ci_hi, _ratio, _ratio_ci_lo,
/// _ratio_ci_hi, _worse_share).
CsvTable summarize(const CsvTable& runs, const std::vector<std::string>& variants, double settle_s,
                   const std::vector<std::string>& baselines = {});

/// tracking_error, plan_ms, kappa: the metrics summarize() compares pair by pair.
const std::vector<std::string>& paired_metric_names();

/// Writes a table as CSV; throws RunError naming the file on failure (disk full).
void write_csv(const std::string& path, const CsvTable& table);

/// The summary as a Markdown table (for report.md and the terminal).
std::string markdown_table(const CsvTable& table, const std::vector<std::string>& columns);

}  // namespace uneven::metrics
