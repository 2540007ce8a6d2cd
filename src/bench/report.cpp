#include "report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "folder_text.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/version.hpp"
#include "uneven/metrics/summary.hpp"

namespace uneven::bench {
namespace fs = std::filesystem;
using metrics::CsvTable;
using metrics::read_csv;
namespace {

std::vector<std::string> variant_names(const CsvTable& summary) {
  std::vector<std::string> names;
  for (const auto& row : summary.rows) names.push_back(row[0]);
  return names;
}

/// The figures plot_run.py left in DIR/figures, as Markdown links.
std::string figure_links(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/figures", ec))
    if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
  if (names.empty()) return "";
  std::sort(names.begin(), names.end());
  std::string s = "\n## Figures\n\n";
  for (const auto& n : names) s += "![" + n.substr(0, n.size() - 4) + "](figures/" + n + ")\n\n";
  return s;
}

/// Each variant against its baseline (the first variant unless it names one), pair by pair,
/// with the bootstrap interval of the ratio of means and what it shows.
std::string paired_section(const CsvTable& summary) {
  if (summary.rows.size() < 2) return "";
  std::string s =
      "\n## Paired comparisons with the baseline (95 % bootstrap intervals)\n\n"
      "| variant | baseline | metric | pairs | ratio | interval | pairs worse | shows |\n"
      "|---|---|---|---|---|---|---|---|\n";
  auto cell = [&summary](const std::vector<std::string>& row, const std::string& col) {
    const int k = summary.column(col);
    return k >= 0 ? row[static_cast<std::size_t>(k)] : std::string();
  };
  for (const auto& row : summary.rows) {
    if (cell(row, "baseline").empty()) continue;
    for (const std::string& m : metrics::paired_metric_names()) {
      const std::string lo = cell(row, m + "_ratio_ci_lo"), hi = cell(row, m + "_ratio_ci_hi");
      std::string shows = "no common pairs";
      if (!lo.empty() && !hi.empty()) {
        const double l = parse_double(lo).value_or(0.0), h = parse_double(hi).value_or(0.0);
        shows = h < 1.0   ? "lower than the baseline"
                : l > 1.0 ? "higher than the baseline"
                          : "no difference shown";
      }
      s += "| " + row[0] + " | " + cell(row, "baseline") + " | " + m + " | " +
           cell(row, m + "_paired_pairs") + " | " + cell(row, m + "_ratio") + " | [" + lo + ", " +
           hi + "] | " + cell(row, m + "_worse_share") + " | " + shows + " |\n";
    }
  }
  return s;
}

/// The paper's Table II beside ours, when the run compares planning methods: per variant the
/// means over produced outputs with their intervals (metrics::method_table).
std::string table2_section(const CsvTable& runs, const std::vector<std::string>& names) {
  const CsvTable t = metrics::method_table(runs, names);
  std::set<std::string> methods;
  for (const auto& row : t.rows) methods.insert(row[1]);
  if (methods.size() < 2) return "";
  auto cell = [&t](const std::vector<std::string>& row, const std::string& col) {
    return row[static_cast<std::size_t>(t.column(col))];
  };
  auto with_interval = [&](const std::vector<std::string>& row, const std::string& col) {
    const std::string m = cell(row, col);
    return m.empty()
               ? std::string("—")
               : m + " [" + cell(row, col + "_ci_lo") + ", " + cell(row, col + "_ci_hi") + "]";
  };
  std::string s =
      "\n## Table II: the methods side by side\n\n"
      "Means over the pairs where a method produced its output (within the limits or not; "
      "CONTRACT.md section 13), with 95 % bootstrap intervals; success = ok / pairs; "
      "within limits = share of produced outputs within 2 % of every limit on the dense "
      "check; t_p in ms, kappa_m in 1/m (the same definition for every method), Tra_err in m "
      "(the same plant and controller).\n\n"
      "| variant | method | produced / pairs | success | within limits | t_p [ms] | kappa_m "
      "[1/m] | Tra_err [m] (tracked) | length [m] | duration [s] |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : t.rows)
    s += "| " + row[0] + " | " + row[1] + " | " + cell(row, "produced") + " / " +
         cell(row, "pairs") + " | " + cell(row, "success_rate") + " | " +
         cell(row, "within_limits_share") + " | " + with_interval(row, "t_p_ms") + " | " +
         with_interval(row, "kappa_m") + " | " + with_interval(row, "tra_err_m") + " (" +
         cell(row, "tracked") + ") | " + cell(row, "length_m_mean") + " | " +
         cell(row, "duration_s_mean") + " |\n";
  s += "\nThe paper's Table II (means over four simulated scenes, > 1 000 pairs each; their "
       "machine, their implementations of the competitors, parameters \"finely tuned\"):\n\n"
       "| method | t_p [s] | kappa_m [1/m] | Tra_err [m] |\n|---|---|---|---|\n"
       "| proposed (Xu et al.) | 0.301 | 0.710 | 0.086 |\n"
       "| Krüsi et al. | 4.696 | 1.530 | — (no timing) |\n"
       "| Jian et al. (PUTN) | 0.450 | 0.910 | 0.101 |\n"
       "| Wang et al. | 0.960 | 0.717 | 0.117 |\n";
  return s;
}

void write_report(const std::string& dir, const CsvTable& summary, const Provenance& p) {
  std::string s = "# Benchmark report: " + p.title + "\n\n";
  s += "Written by `" + p.writer + "` on " + utc_now() + " (commit " + git_commit() +
       "). Definitions: README, \"Metrics\".\n\n";
  if (!p.complete)
    s += "**Incomplete** (`complete: false`): " + p.why_incomplete +
         ". The tables cover the rows written.\n\n";
  s += "## Outcomes\n\n" +
       metrics::markdown_table(
           summary, {"variant", "pairs", "success_rate", "plan_success_rate", "ok", "no_path",
                     "not_converged", "infeasible", "tracking_diverged", "timeout", "error"}) +
       "\n## Planning time (ok pairs) [ms]\n\n" +
       metrics::markdown_table(summary,
                               {"variant", "plan_ms_mean", "plan_ms_median", "plan_ms_p95",
                                "front_end_ms_mean", "back_end_ms_mean", "plan_ms_mean_all"}) +
       "\n## Tracking simulation\n\n" +
       metrics::markdown_table(summary,
                               {"variant", "track_ms_mean", "track_realtime_factor_median"}) +
       "\n## Trajectory quality\n\n" +
       metrics::markdown_table(
           summary, {"variant", "kappa_mean", "tracking_error_mean_m", "tracking_error_p95_m",
                     "max_rel_violation_max", "common_pairs", "kappa_mean_common",
                     "tracking_error_mean_common_m"}) +
       table2_section(read_csv(dir + "/runs.csv"), variant_names(summary)) +
       paired_section(summary) +
       "\nFiles: `runs.csv` (one row per pair and variant), `summary.csv`, `pairs.csv`, "
       "`config.yaml`, "
       "`variants.yaml`, `meta.yaml`.\n" +
       figure_links(dir);
  write_text_file(dir + "/report.md", s);
}

}  // namespace

void finish_folder(const std::string& dir, const std::vector<std::string>& names,
                   const Provenance& p) {
  const CsvTable runs = read_csv(dir + "/runs.csv");
  const config::Config config = config::load_config(dir + "/config.yaml", {});
  const YAML::Node variants = load_folder_yaml(dir + "/variants.yaml");
  std::vector<std::string> baselines;
  for (const auto& v : variants)
    baselines.push_back(v["baseline"] && v["baseline"].IsScalar() ? v["baseline"].Scalar() : "");
  CsvTable summary = metrics::summarize(runs, names, config.tracking.settle_s, baselines);
  // Whether the summary covers every pair of the run (CONTRACT.md section 12).
  summary.header.push_back("complete");
  for (auto& row : summary.rows) row.push_back(p.complete ? "true" : "false");
  // One column per key a variant sets, with each variant's value (the base configuration's where
  // it sets none), so that sweeps can be read and gated by parameter.
  std::vector<std::string> keys;
  for (const auto& v : variants)
    if (v["set"] && v["set"].IsMap())
      for (const auto& kv : v["set"])
        if (std::find(keys.begin(), keys.end(), kv.first.Scalar()) == keys.end())
          keys.push_back(kv.first.Scalar());
  for (const auto& key : keys) {
    summary.header.push_back(key);
    for (std::size_t i = 0; i < summary.rows.size(); ++i) {
      std::string value = config::value_text(config, key);
      for (const auto& v : variants)
        if (v["name"] && v["name"].Scalar() == summary.rows[i][0] && v["set"] && v["set"][key]) {
          YAML::Emitter e;
          e << YAML::Flow << v["set"][key];
          value = e.c_str();
        }
      summary.rows[i].push_back(value);
    }
  }
  metrics::write_csv(dir + "/summary.csv", summary);
  write_report(dir, summary, p);
}

}  // namespace uneven::bench
