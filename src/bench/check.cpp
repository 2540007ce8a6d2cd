#include "uneven/bench/check.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "uneven/bench/folder.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/metrics/summary.hpp"

namespace uneven::bench {
using metrics::CsvTable;
using metrics::read_csv;

namespace {

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

namespace {

struct Bound {
  std::optional<double> min, max;
  std::optional<double> min_ratio, max_ratio;  ///< of the value to the baseline's
  bool relative() const { return min_ratio || max_ratio; }
};

Bound read_bound(const YAML::Node& n, const std::string& file, const std::string& what) {
  const std::string at = file + ":" + std::to_string(n.Mark().line + 1);
  if (!n.IsMap())
    throw InputError(at + ": " + what +
                     ": expected {min: X}, {max: X}, {min_ratio: R} or {max_ratio: R}");
  Bound b;
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    const auto v = kv.second.IsScalar() ? parse_double(kv.second.Scalar()) : std::nullopt;
    if (!v || !std::isfinite(*v))
      throw InputError(at + ": " + what + "." + k + ": expected a finite number");
    if (k == "min")
      b.min = *v;
    else if (k == "max")
      b.max = *v;
    else if (k == "min_ratio")
      b.min_ratio = *v;
    else if (k == "max_ratio")
      b.max_ratio = *v;
    else
      throw InputError(at + ": " + what + ": unknown key '" + k +
                       "' (expected min, max, min_ratio or max_ratio)");
  }
  if (!b.min && !b.max && !b.relative())
    throw InputError(at + ": " + what + ": expected min, max, min_ratio or max_ratio");
  return b;
}

/// `baseline`: the baseline folder's value of the metric for this variant (ratio bounds only).
void judge(CheckOutcome& o, const std::string& who, const std::string& metric,
           const std::string& text, const Bound& b, const std::optional<std::string>& baseline) {
  const auto v = parse_double(text);
  auto line = [&](const char* kind, double bound, bool pass, const std::string& value,
                  const std::string& margin) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-28s %-30s %12s %4s %-10.6g %12s  %s\n", who.c_str(),
                  metric.c_str(), value.c_str(), kind, bound, margin.c_str(),
                  pass ? "PASS" : "FAIL");
    o.table += buf;
    pass ? ++o.passed : ++o.failed;
  };
  for (const auto& [kind, bound] :
       {std::pair<const char*, std::optional<double>>{"min", b.min}, {"max", b.max}}) {
    if (!bound) continue;
    if (!v) {
      line(kind, *bound, false, "(none)", "");
      continue;
    }
    const double margin = std::string(kind) == "min" ? *v - *bound : *bound - *v;
    line(kind, *bound, margin >= 0.0, fmt(*v), fmt(margin, "%+.4g"));
  }
  // Relative to a baseline folder: value / baseline against the ratio.
  const auto base = baseline ? parse_double(*baseline) : std::nullopt;
  for (const auto& [kind, bound] :
       {std::pair<const char*, std::optional<double>>{"min*", b.min_ratio},
        {"max*", b.max_ratio}}) {
    if (!bound) continue;
    if (!v || !base || *base == 0.0) {
      line(kind, *bound, false, !v ? "(none)" : "(no base)", "");
      continue;
    }
    const double ratio = *v / *base;
    const double margin = std::string(kind) == "min*" ? ratio - *bound : *bound - ratio;
    line(kind, *bound, margin >= 0.0, fmt(*v) + "/" + fmt(*base), fmt(margin, "%+.4g"));
  }
}

}  // namespace

CheckOutcome check_results(const std::string& results, const std::string& thresholds_path,
                           bool allow_partial, const std::string& baseline_dir) {
  namespace fs = std::filesystem;
  const bool is_dir = fs::is_directory(results);
  CheckOutcome o;
  if (is_dir && fs::exists(results + "/meta.yaml")) {
    const FolderState st = folder_state(results);
    o.complete = st.complete;
    o.why_incomplete = st.why;
    if (!st.complete && !allow_partial)
      throw RunError("uneven check: " + results + " is incomplete: " + st.why +
                     "; a gate on partial results would pass on a fraction of the pairs (give "
                     "--allow-partial to check it anyway)");
  }
  const std::string summary_path = is_dir ? results + "/summary.csv" : results;
  if (!fs::exists(summary_path))
    throw InputError(summary_path + ": no such file (expected a results folder or a summary.csv)");
  const CsvTable summary = read_csv(summary_path);
  if (summary.column("variant") < 0)
    throw InputError(summary_path + ": not a summary (no variant column)");
  if (thresholds_path.empty()) throw InputError("uneven check: --thresholds FILE is required");
  CsvTable baseline;
  if (!baseline_dir.empty()) {
    const std::string bp =
        fs::is_directory(baseline_dir) ? baseline_dir + "/summary.csv" : baseline_dir;
    if (!fs::exists(bp))
      throw InputError(bp + ": no such file (--baseline expects a results folder or summary.csv)");
    baseline = read_csv(bp);
  }
  auto baseline_value = [&](const std::string& variant,
                            const std::string& metric) -> std::optional<std::string> {
    const int k = baseline.column(metric);
    if (k < 0) return std::nullopt;
    for (const auto& row : baseline.rows)
      if (row[0] == variant) return row[static_cast<std::size_t>(k)];
    return std::nullopt;
  };
  YAML::Node root;
  try {
    root = YAML::LoadFile(thresholds_path);
  } catch (const YAML::BadFile&) {
    throw InputError(thresholds_path + ": cannot open thresholds file");
  } catch (const YAML::ParserException& e) {
    throw InputError(thresholds_path + ":" + std::to_string(e.mark.line + 1) +
                     ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(thresholds_path + ": expected a mapping of METRIC: {min|max: X}");

  char head[256];
  std::snprintf(head, sizeof head, "%-28s %-30s %12s %4s %-10s %12s  %s\n", "variant", "metric",
                "value", "", "bound", "margin", "result");
  o.table += head;
  auto metric_column = [&](const std::string& metric, const YAML::Node& at) {
    const int k = summary.column(metric);
    if (k < 0) {
      std::string known;
      for (const auto& h : summary.header) known += (known.empty() ? "" : ", ") + h;
      throw InputError(thresholds_path + ":" + std::to_string(at.Mark().line + 1) +
                       ": unknown metric '" + metric + "' (summary columns: " + known + ")");
    }
    return k;
  };
  auto apply_one = [&](const YAML::Node& key, const YAML::Node& value,
                       const std::string* only_variant) {
    const std::string metric = key.Scalar();
    const int k = metric_column(metric, key);
    const Bound b = read_bound(value, thresholds_path, metric);
    if (b.relative() && baseline_dir.empty())
      throw InputError(thresholds_path + ":" + std::to_string(key.Mark().line + 1) + ": " + metric +
                       ": min_ratio/max_ratio need --baseline DIR");
    for (const auto& row : summary.rows)
      if (!only_variant || row[0] == *only_variant)
        judge(o, row[0], metric, row[static_cast<std::size_t>(k)], b,
              baseline_value(row[0], metric));
  };
  auto apply = [&](const YAML::Node& map, const std::string* only_variant) {
    for (const auto& kv : map) apply_one(kv.first, kv.second, only_variant);
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == "variants") {
      if (!kv.second.IsMap())
        throw InputError(thresholds_path + ": variants: expected {NAME: {METRIC: ...}}");
      for (const auto& vk : kv.second) {
        const std::string name = vk.first.Scalar();
        bool found = false;
        for (const auto& row : summary.rows) found = found || row[0] == name;
        if (!found)
          throw InputError(thresholds_path + ":" + std::to_string(vk.first.Mark().line + 1) +
                           ": variant '" + name + "' is not in " + summary_path);
        if (!vk.second.IsMap())
          throw InputError(thresholds_path + ": variants." + name + ": expected a mapping");
        apply(vk.second, &name);
      }
    } else if (key == "rows") {
      if (!is_dir)
        throw InputError(thresholds_path + ": rows: thresholds need a results folder (runs.csv)");
      const CsvTable runs = read_csv(results + "/runs.csv");
      if (!kv.second.IsMap())
        throw InputError(thresholds_path + ": rows: expected {COLUMN: {min|max: X}}");
      for (const auto& ck : kv.second) {
        const std::string col = ck.first.Scalar();
        const int k = runs.column(col);
        if (k < 0)
          throw InputError(thresholds_path + ": rows: unknown column '" + col + "' in runs.csv");
        const Bound b = read_bound(ck.second, thresholds_path, "rows." + col);
        CheckOutcome rows;
        for (const auto& row : runs.rows)
          if (!trim(row[static_cast<std::size_t>(k)]).empty())
            judge(rows, row[0] + " pair " + row[1], col, row[static_cast<std::size_t>(k)], b,
                  std::nullopt);
        o.passed += rows.passed;
        o.failed += rows.failed;
        // Only the failing rows are listed; the passing ones are counted.
        for (const auto& l : split(rows.table, '\n'))
          if (l.find("FAIL") != std::string::npos) o.table += l + "\n";
        char buf[160];
        std::snprintf(buf, sizeof buf, "%-28s %-30s %d rows pass, %d fail\n", "(every row)",
                      col.c_str(), rows.passed, rows.failed);
        o.table += buf;
      }
    } else {
      apply_one(kv.first, kv.second, nullptr);  // the original nodes keep their line numbers
    }
  }
  return o;
}

}  // namespace uneven::bench
