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

/// The paper's Table II per variant (CONTRACT.md section 13): means over the rows where the
/// method produced its output (a trajectory, or a path with its curvature for untimed methods),
/// whether or not it keeps every limit, each with a seeded 95 % bootstrap interval: t_p
/// (plan_ms), kappa_m (kappa_mean), Tra_err (tracking_error_mean_m, over the tracked rows),
/// with success (ok / pairs), the share of produced outputs within 2 % of every limit
/// (max_rel_violation <= 0.02), and the mean length and duration. Columns: variant, method,
/// pairs, produced, success_rate, within_limits_share, t_p_ms, t_p_ms_ci_lo, t_p_ms_ci_hi,
/// kappa_m, kappa_m_ci_lo, kappa_m_ci_hi, tra_err_m, tra_err_m_ci_lo, tra_err_m_ci_hi, tracked,
/// length_m_mean, duration_s_mean.
CsvTable method_table(const CsvTable& runs, const std::vector<std::string>& variants);

/// tracking_error, plan_ms, kappa: the metrics summarize() compares pair by pair.
const std::vector<std::string>& paired_metric_names();

/// Writes a table as CSV; throws RunError naming the file on failure (disk full).
void write_csv(const std::string& path, const CsvTable& table);

/// The summary as a Markdown table (for report.md and the terminal).
std::string markdown_table(const CsvTable& table, const std::vector<std::string>& columns);

}  // namespace uneven::metrics
