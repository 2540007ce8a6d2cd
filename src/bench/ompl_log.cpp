// A results folder as an OMPL benchmark log (ompl_benchmark_statistics, Planner Arena).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iterator>
#include <optional>

#include "folder_text.hpp"
#include "uneven/bench/runner.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/status.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/version.hpp"
#include "uneven/metrics/summary.hpp"

namespace uneven::bench {
namespace fs = std::filesystem;
using metrics::CsvTable;
using metrics::read_csv;

void write_ompl_log(const std::string& dir, const std::string& path) {
  const CsvTable runs = read_csv(dir + "/runs.csv");
  const YAML::Node meta_root = load_folder_yaml(dir + "/meta.yaml");
  auto meta = [&](const char* key) {
    const YAML::Node n = meta_root[key];
    return n && n.IsScalar() ? n.Scalar() : std::string();
  };
  const config::Config config = config::load_config(dir + "/config.yaml", {});
  // Numeric columns: everything except the identifiers and free text.
  std::vector<int> numeric;
  for (std::size_t i = 0; i < runs.header.size(); ++i)
    if (runs.header[i] != "variant" && runs.header[i] != "status" && runs.header[i] != "message")
      numeric.push_back(static_cast<int>(i));
  const int cv = runs.column("variant"), cs = runs.column("status"), cp = runs.column("plan_ms");
  double total_s = 0.0;
  for (const auto& r : runs.rows)
    if (cp >= 0) total_s += parse_double(r[static_cast<std::size_t>(cp)]).value_or(0.0) / 1000.0;

  std::string s = "uneven version " + std::string(version()) + "\n";
  s += "Experiment " + fs::path(dir).filename().string() + "\n";
  s += "Running on " + (meta("host").empty() ? host_name() : meta("host")) + "\n";
  s += "Starting at " + meta("start_time") + "\n";
  s += "<<<|\nuneven " + std::string(version()) + " (commit " + meta("git_commit") +
       "), scenario " + meta("scenario") + ", terrain " + meta("terrain") + "\nconfiguration:\n" +
       config::to_yaml(config) + "|>>>\n";
  s += "<<<|\n" + meta("cpu") + "\n|>>>\n";
  s += std::to_string(config.frontend.seed) + " is the random seed\n";
  s += format_double(config.frontend.time_limit_s + config.backend.time_limit_s) +
       " seconds per run\n";
  s += "0 MB per run\n";
  s += format_double(total_s) + " seconds spent to collect the data\n";
  s += "1 enum type\nstatus";
  for (PlanStatus st : kAllStatuses) s += std::string("|") + status_name(st);
  s += "\n";
  const std::vector<std::string> names = variant_names(dir + "/variants.yaml");
  s += std::to_string(names.size()) + " planners\n";
  for (const auto& name : names) {
    std::string planner = "uneven_" + name;
    for (char& ch : planner)
      if (ch == ' ') ch = '_';
    s += planner + "\n0 common properties\n";
    s += std::to_string(numeric.size() + 3) + " properties for each run\n";
    s += "time REAL\nsolved BOOLEAN\nstatus ENUM\n";
    for (int k : numeric) s += runs.header[static_cast<std::size_t>(k)] + " REAL\n";
    std::string rows;
    int count = 0;
    for (const auto& r : runs.rows) {
      if (r[static_cast<std::size_t>(cv)] != name) continue;
      ++count;
      const std::string& st = r[static_cast<std::size_t>(cs)];
      const auto plan = cp >= 0 ? parse_double(r[static_cast<std::size_t>(cp)]) : std::nullopt;
      rows += (plan ? format_double(*plan / 1000.0) : std::string()) + "; " +
              (st == "ok" ? "1" : "0") + "; ";
      int idx = 0;
      for (int i = 0; i < static_cast<int>(std::size(kAllStatuses)); ++i)
        if (st == status_name(kAllStatuses[i])) idx = i;
      rows += std::to_string(idx) + "; ";
      for (int k : numeric) rows += r[static_cast<std::size_t>(k)] + "; ";
      rows += "\n";
    }
    s += std::to_string(count) + " runs\n" + rows + ".\n";
  }
  write_text_file(path, s);
}

}  // namespace uneven::bench
