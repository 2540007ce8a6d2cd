#include "uneven/metrics/summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "uneven/backend/assess.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/stats.hpp"
#include "uneven/core/text.hpp"

namespace uneven::metrics {
namespace {

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Columns {
  int variant, pair, status, plan, front, back, kappa, track_err, viol, track_ms, duration, length;
};

/// What the like-for-like columns compare of one pair and variant.
struct Tracked {
  double err, kappa, duration, length;
};

std::optional<double> number(const std::vector<std::string>& row, int col) {
  if (col < 0 || trim(row[static_cast<std::size_t>(col)]).empty()) return std::nullopt;
  return parse_double(row[static_cast<std::size_t>(col)]);
}

/// One metric of two variants over the pairs both have it for.
struct Paired {
  std::vector<double> base, other;
};

/// Paired comparison of `other` against `base` (CONTRACT.md 8: over common pairs): mean of the
/// differences, ratio of the means, each with a 95 % percentile bootstrap interval over pairs
/// (2 000 resamples, a fixed seed: the same rows give the same interval), and the share of pairs
/// where `other` is larger (worse for error, time and curvature).
struct PairedStats {
  double diff = 0, diff_lo = 0, diff_hi = 0, ratio = 0, ratio_lo = 0, ratio_hi = 0, worse = 0;
};

constexpr int kResamples = 2000;
constexpr std::uint64_t kBootstrapSeed = 0x5EEDB007ULL;

/// 95 % percentile bootstrap interval of the mean of `x` (resampled with a fixed seed).
std::pair<double, double> mean_interval(const std::vector<double>& x) {
  const std::size_t n = x.size();
  Rng rng(kBootstrapSeed);
  std::vector<double> means(kResamples);
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) sum += x[rng.index(n)];
    m = sum / n;
  }
  return {quantile_of(means, 0.025), quantile_of(means, 0.975)};
}

PairedStats paired_stats(const Paired& p) {
  PairedStats s;
  const std::size_t n = p.base.size();
  if (n == 0) return s;
  auto stats_of = [&](const std::vector<std::size_t>* pick, double* diff, double* ratio) {
    double sb = 0, so = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = pick ? (*pick)[k] : k;
      sb += p.base[i];
      so += p.other[i];
    }
    *diff = (so - sb) / n;
    *ratio = sb > 0 ? so / sb : 0.0;
  };
  stats_of(nullptr, &s.diff, &s.ratio);
  int worse = 0;
  for (std::size_t i = 0; i < n; ++i) worse += p.other[i] > p.base[i];
  s.worse = static_cast<double>(worse) / n;
  Rng rng(kBootstrapSeed);
  std::vector<double> diffs(kResamples), ratios(kResamples);
  std::vector<std::size_t> pick(n);
  for (int b = 0; b < kResamples; ++b) {
    for (std::size_t k = 0; k < n; ++k) pick[k] = rng.index(n);
    stats_of(&pick, &diffs[b], &ratios[b]);
  }
  s.diff_lo = quantile_of(diffs, 0.025);
  s.diff_hi = quantile_of(diffs, 0.975);
  s.ratio_lo = quantile_of(ratios, 0.025);
  s.ratio_hi = quantile_of(ratios, 0.975);
  return s;
}

/// The metrics compared pair by pair against the baseline variant, and their runs.csv columns.
constexpr std::array<std::pair<const char*, const char*>, 3> kPairedMetrics{
    {{"tracking_error", "tracking_error_mean_m"}, {"plan_ms", "plan_ms"}, {"kappa", "kappa_mean"}}};

}  // namespace

const std::vector<std::string>& paired_metric_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> v;
    for (const auto& m : kPairedMetrics) v.push_back(m.first);
    return v;
  }();
  return kNames;
}

CsvTable summarize(const CsvTable& runs, const std::vector<std::string>& variants, double settle_s,
                   const std::vector<std::string>& baselines) {
  const Columns c{runs.column("variant"),
                  runs.column("pair_id"),
                  runs.column("status"),
                  runs.column("plan_ms"),
                  runs.column("front_end_ms"),
                  runs.column("back_end_ms"),
                  runs.column("kappa_mean"),
                  runs.column("tracking_error_mean_m"),
                  runs.column("max_rel_violation"),
                  runs.column("track_ms"),
                  runs.column("duration_s"),
                  runs.column("length_m")};
  if (!runs.rows.empty() && (c.variant < 0 || c.pair < 0 || c.status < 0))
    throw InputError("runs.csv: missing the variant, pair_id or status column");
  // Pairs every variant tracked, for the like-for-like columns.
  std::map<std::string, std::map<std::string, Tracked>> tracked;  // pair -> variant -> values
  for (const auto& row : runs.rows) {
    const auto err = number(row, c.track_err), kappa = number(row, c.kappa);
    if (err && kappa)
      tracked[row[static_cast<std::size_t>(c.pair)]][row[static_cast<std::size_t>(c.variant)]] = {
          *err, *kappa, number(row, c.duration).value_or(0.0), number(row, c.length).value_or(0.0)};
  }
  std::set<std::string> common;
  for (const auto& [pair, by_variant] : tracked) {
    bool all = true;
    for (const auto& v : variants) all = all && by_variant.count(v);
    if (all) common.insert(pair);
  }

  CsvTable out;
  out.header = {"variant", "pairs", "success_rate", "plan_success_rate"};
  for (PlanStatus st : kAllStatuses) out.header.push_back(status_name(st));
  for (const char* h : {"plan_ms_mean",
                        "plan_ms_median",
                        "plan_ms_p95",
                        "plan_ms_mean_all",
                        "front_end_ms_mean",
                        "back_end_ms_mean",
                        "kappa_mean",
                        "tracking_error_mean_m",
                        "tracking_error_mean_ci_lo_m",
                        "tracking_error_mean_ci_hi_m",
                        "tracking_error_p95_m",
                        "max_rel_violation_max",
                        "common_pairs",
                        "kappa_mean_common",
                        "tracking_error_mean_common_m",
                        "track_ms_mean",
                        "track_realtime_factor_median",
                        "duration_s_mean",
                        "length_m_mean",
                        "duration_s_mean_common",
                        "length_m_mean_common"})
    out.header.push_back(h);
  // Paired comparisons with the first variant (the baseline): empty on the baseline's row.
  out.header.push_back("baseline");
  for (const auto& [name, column] : kPairedMetrics) {
    (void)column;
    for (const char* suffix : {"_paired_pairs", "_diff_mean", "_diff_ci_lo", "_diff_ci_hi",
                               "_ratio", "_ratio_ci_lo", "_ratio_ci_hi", "_worse_share"})
      out.header.push_back(std::string(name) + suffix);
  }
  // pair -> variant -> value, per paired metric (rows with the value present).
  std::vector<std::map<std::string, std::map<std::string, double>>> by_metric;
  for (const auto& m : kPairedMetrics) {
    const int col = runs.column(m.second);
    auto& table = by_metric.emplace_back();
    for (const auto& row : runs.rows)
      if (const auto x = number(row, col))
        table[row[static_cast<std::size_t>(c.pair)]][row[static_cast<std::size_t>(c.variant)]] = *x;
  }
  // In pair order: a batch writes rows as its pairs finish, which depends on --jobs and on the
  // machine, and the bootstrap resamples by position (and sums round by order).
  std::vector<const std::vector<std::string>*> in_pair_order;
  for (const auto& row : runs.rows) in_pair_order.push_back(&row);
  std::stable_sort(in_pair_order.begin(), in_pair_order.end(), [&c](const auto* a, const auto* b) {
    return number(*a, c.pair).value_or(0.0) < number(*b, c.pair).value_or(0.0);
  });
  for (const auto& v : variants) {
    std::map<std::string, int> counts;
    std::vector<double> plan_ok, plan_all, front_ok, back_ok, kappa_ok, err, viol, kappa_common,
        err_common, track, realtime, duration_ok, length_ok, duration_common, length_common;
    int pairs = 0, plan_success = 0;
    for (const auto* row_in_order : in_pair_order) {
      const std::vector<std::string>& row = *row_in_order;
      if (row[static_cast<std::size_t>(c.variant)] != v) continue;
      ++pairs;
      const std::string& st = row[static_cast<std::size_t>(c.status)];
      ++counts[st];
      const bool ok = st == "ok";
      if (const auto x = number(row, c.plan)) {
        plan_all.push_back(*x);
        if (ok) plan_ok.push_back(*x);
      }
      if (ok) {
        if (const auto x = number(row, c.front)) front_ok.push_back(*x);
        if (const auto x = number(row, c.back)) back_ok.push_back(*x);
        if (const auto x = number(row, c.kappa)) kappa_ok.push_back(*x);
        if (const auto x = number(row, c.duration)) duration_ok.push_back(*x);
        if (const auto x = number(row, c.length)) length_ok.push_back(*x);
      }
      const auto vi = number(row, c.viol);
      if (vi) viol.push_back(*vi);
      if ((ok || st == "tracking_diverged") && vi && *vi <= backend::kDenseTolerance)
        ++plan_success;
      if (const auto x = number(row, c.track_err)) err.push_back(*x);
      if (const auto tm = number(row, c.track_ms)) {
        track.push_back(*tm);
        // Simulated time: the trajectory plus the settling window (tracking.settle_s).
        if (const auto d = number(row, c.duration); d && *tm > 0)
          realtime.push_back((*d + settle_s) * 1000.0 / *tm);
      }
      const std::string& pair = row[static_cast<std::size_t>(c.pair)];
      if (common.count(pair)) {
        const Tracked& e = tracked[pair][v];
        err_common.push_back(e.err);
        kappa_common.push_back(e.kappa);
        duration_common.push_back(e.duration);
        length_common.push_back(e.length);
      }
    }
    std::vector<std::string> r = {
        v, std::to_string(pairs),
        fmt(pairs ? static_cast<double>(counts["ok"]) / pairs : 0.0, "%.4f"),
        fmt(pairs ? static_cast<double>(plan_success) / pairs : 0.0, "%.4f")};
    for (PlanStatus st : kAllStatuses) r.push_back(std::to_string(counts[status_name(st)]));
    auto opt = [](const std::vector<double>& x, double value, const char* f = "%.6g") {
      return x.empty() ? std::string() : fmt(value, f);
    };
    r.push_back(opt(plan_ok, mean_of(plan_ok), "%.3f"));
    r.push_back(opt(plan_ok, quantile_of(plan_ok, 0.5), "%.3f"));
    r.push_back(opt(plan_ok, quantile_of(plan_ok, 0.95), "%.3f"));
    r.push_back(opt(plan_all, mean_of(plan_all), "%.3f"));
    r.push_back(opt(front_ok, mean_of(front_ok), "%.3f"));
    r.push_back(opt(back_ok, mean_of(back_ok), "%.3f"));
    r.push_back(opt(kappa_ok, mean_of(kappa_ok)));
    r.push_back(opt(err, mean_of(err)));
    if (err.empty()) {
      r.insert(r.end(), 2, std::string());
    } else {
      const auto [lo, hi] = mean_interval(err);
      r.push_back(fmt(lo));
      r.push_back(fmt(hi));
    }
    r.push_back(opt(err, quantile_of(err, 0.95)));
    r.push_back(opt(viol, viol.empty() ? 0.0 : *std::max_element(viol.begin(), viol.end())));
    r.push_back(std::to_string(common.size()));
    r.push_back(opt(kappa_common, mean_of(kappa_common)));
    r.push_back(opt(err_common, mean_of(err_common)));
    r.push_back(opt(track, mean_of(track), "%.3f"));
    r.push_back(opt(realtime, quantile_of(realtime, 0.5), "%.1f"));
    r.push_back(opt(duration_ok, mean_of(duration_ok)));
    r.push_back(opt(length_ok, mean_of(length_ok)));
    r.push_back(opt(duration_common, mean_of(duration_common)));
    r.push_back(opt(length_common, mean_of(length_common)));
    // The named baseline, else the first variant (which has none of its own).
    const std::size_t vi = out.rows.size();
    const std::string base =
        vi < baselines.size() && !baselines[vi].empty() ? baselines[vi] : variants.front();
    const bool is_baseline = base == v;
    r.push_back(is_baseline ? std::string() : base);
    for (const auto& table : by_metric) {
      Paired p;
      for (const auto& [pair, values] : table) {
        const auto b = values.find(base), o = values.find(v);
        if (b == values.end() || o == values.end()) continue;
        p.base.push_back(b->second);
        p.other.push_back(o->second);
      }
      r.push_back(is_baseline ? std::string() : std::to_string(p.base.size()));
      if (is_baseline || p.base.empty()) {
        r.insert(r.end(), 7, std::string());
        continue;
      }
      const PairedStats ps = paired_stats(p);
      for (double x : {ps.diff, ps.diff_lo, ps.diff_hi}) r.push_back(fmt(x));
      for (double x : {ps.ratio, ps.ratio_lo, ps.ratio_hi}) r.push_back(fmt(x, "%.4f"));
      r.push_back(fmt(ps.worse, "%.4f"));
    }
    out.rows.push_back(std::move(r));
  }
  return out;
}

CsvTable method_table(const CsvTable& runs, const std::vector<std::string>& variants) {
  const int variant = runs.column("variant"), method = runs.column("method"),
            pair = runs.column("pair_id"), status = runs.column("status"),
            plan = runs.column("plan_ms"), kappa = runs.column("kappa_mean"),
            err = runs.column("tracking_error_mean_m"), viol = runs.column("max_rel_violation"),
            length = runs.column("length_m"), duration = runs.column("duration_s");
  CsvTable out;
  out.header = {"variant",   "method",          "pairs",
                "produced",  "success_rate",    "within_limits_share",
                "t_p_ms",    "t_p_ms_ci_lo",    "t_p_ms_ci_hi",
                "kappa_m",   "kappa_m_ci_lo",   "kappa_m_ci_hi",
                "tra_err_m", "tra_err_m_ci_lo", "tra_err_m_ci_hi",
                "tracked",   "length_m_mean",   "duration_s_mean"};
  if (variant < 0 || pair < 0 || status < 0) return out;
  // In pair order, as summarize(): the intervals do not depend on the order rows were written.
  std::vector<const std::vector<std::string>*> rows;
  for (const auto& row : runs.rows) rows.push_back(&row);
  std::stable_sort(rows.begin(), rows.end(), [pair](const auto* a, const auto* b) {
    return number(*a, pair).value_or(0.0) < number(*b, pair).value_or(0.0);
  });
  for (const auto& v : variants) {
    std::string name;
    int pairs = 0, ok = 0, within = 0;
    std::vector<double> tp, km, te, len, dur;
    for (const auto* rp : rows) {
      const auto& row = *rp;
      if (row[static_cast<std::size_t>(variant)] != v) continue;
      ++pairs;
      if (method >= 0) name = row[static_cast<std::size_t>(method)];
      ok += row[static_cast<std::size_t>(status)] == "ok";
      const auto k = number(row, kappa);
      if (!k) continue;  // no output
      km.push_back(*k);
      if (const auto x = number(row, plan)) tp.push_back(*x);
      if (const auto x = number(row, err)) te.push_back(*x);
      if (const auto x = number(row, length)) len.push_back(*x);
      if (const auto x = number(row, duration)) dur.push_back(*x);
      const auto vi = number(row, viol);
      within += vi && *vi <= backend::kDenseTolerance;
    }
    std::vector<std::string> r = {
        v,
        name,
        std::to_string(pairs),
        std::to_string(km.size()),
        fmt(pairs ? static_cast<double>(ok) / pairs : 0.0, "%.4f"),
        km.empty() ? std::string() : fmt(static_cast<double>(within) / km.size(), "%.4f")};
    for (const std::vector<double>* x : {&tp, &km, &te}) {
      if (x->empty()) {
        r.insert(r.end(), 3, std::string());
        continue;
      }
      const auto [lo, hi] = mean_interval(*x);
      for (double y : {mean_of(*x), lo, hi}) r.push_back(fmt(y, "%.4g"));
    }
    r.push_back(std::to_string(te.size()));
    r.push_back(len.empty() ? std::string() : fmt(mean_of(len), "%.4g"));
    r.push_back(dur.empty() ? std::string() : fmt(mean_of(dur), "%.4g"));
    out.rows.push_back(std::move(r));
  }
  return out;
}

void write_csv(const std::string& path, const CsvTable& table) {
  std::string text;
  auto line = [&text](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) text += (i ? "," : "") + csv_text(cells[i]);
    text += "\n";
  };
  line(table.header);
  for (const auto& r : table.rows) line(r);
  write_text_file_atomically(path, text);
}

std::string markdown_table(const CsvTable& table, const std::vector<std::string>& columns) {
  std::string s = "|";
  for (const auto& c : columns) s += " " + c + " |";
  s += "\n|";
  for (std::size_t i = 0; i < columns.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : table.rows) {
    s += "|";
    for (const auto& c : columns) {
      const int k = table.column(c);
      s += " " + (k >= 0 ? r[static_cast<std::size_t>(k)] : std::string()) + " |";
    }
    s += "\n";
  }
  return s;
}

}  // namespace uneven::metrics
