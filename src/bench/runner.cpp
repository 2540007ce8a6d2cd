#include "uneven/bench/runner.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "uneven/bench/folder.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/cpus.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/install.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/progress.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/version.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/metrics/record.hpp"
#include "uneven/metrics/summary.hpp"
#include "uneven/pipeline/evaluate.hpp"
#include "uneven/pipeline/world.hpp"

namespace uneven::bench {
namespace fs = std::filesystem;
using metrics::CsvTable;
using metrics::PairRecord;
using metrics::read_csv;
namespace {

std::atomic<bool> g_interrupted{false};

std::atomic<long long> g_first_sigint_ns{0};

long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// First SIGINT: stop taking pairs, finish the rows in flight. A second one more than a second
/// later stops at once (tools such as timeout(1) deliver one signal twice, within microseconds).
extern "C" void on_sigint(int) {
  const long long now = monotonic_ns();
  long long first = 0;
  if (g_first_sigint_ns.compare_exchange_strong(first, now)) {
    g_interrupted.store(true);
    return;
  }
  if (now - first > 1000000000LL) _exit(130);
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return trim(line.substr(line.find(':') + 1));
  return "unknown";
}

/// "[a, b, c]" with enough digits for UTM coordinates.
template <std::size_t N>
std::string list_text(const std::array<double, N>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

/// A YAML double-quoted scalar: quotes, backslashes and control characters escaped, so a
/// folder or scenario name cannot break meta.yaml.
std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// A word for a POSIX shell: single-quoted, so the printed resume hint works verbatim.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

/// The world of one mapping configuration (variants that only change the planner share it).
struct MapBundle {
  std::string signature;
  std::unique_ptr<pipeline::World> world;
};

std::string mapping_signature(const config::Config& c) {
  std::string s;
  for (const auto& key : config::parameter_keys())
    if (key.rfind("mapping.", 0) == 0 || key.rfind("limits.", 0) == 0)
      s += key + "=" + config::value_text(c, key) + "\n";
  return s;
}

std::string variants_yaml(const std::vector<config::Variant>& variants) {
  std::string s;
  for (const auto& v : variants) {
    s += "- name: " + yaml_quote(v.name) + "\n";
    if (!v.baseline.empty()) s += "  baseline: " + yaml_quote(v.baseline) + "\n";
    s += "  set: {";
    for (std::size_t i = 0; i < v.sets.size(); ++i)
      s += (i ? ", " : "") + v.sets[i].first + ": " + v.sets[i].second;
    s += "}\n";
  }
  return s;
}

std::string pairs_text(const std::vector<PosePair>& pairs) {
  std::string s = "pair_id,sx,sy,syaw,gx,gy,gyaw\n";
  char buf[256];
  for (const auto& p : pairs) {
    std::snprintf(buf, sizeof buf, "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", p.id, p.start.x, p.start.y,
                  p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw);
    s += buf;
  }
  return s;
}

/// First differing line of two texts, for the --resume refusal.
std::string first_difference(const std::string& a, const std::string& b) {
  const auto la = split(a, '\n'), lb = split(b, '\n');
  for (std::size_t i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const std::string x = i < la.size() ? la[i] : "(end)", y = i < lb.size() ? lb[i] : "(end)";
    if (x != y)
      return "line " + std::to_string(i + 1) + ": folder has '" + x + "', this run has '" + y + "'";
  }
  return "identical";
}

/// A YAML file this tool wrote into a results folder; a damaged one is an input error naming it.
YAML::Node load_folder_yaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": cannot read (" + e.what() + ")");
  }
}

/// The variant names of a folder's variants.yaml, in run order.
std::vector<std::string> variant_names(const std::string& variants_path) {
  std::vector<std::string> names;
  const YAML::Node root = load_folder_yaml(variants_path);
  if (!root.IsSequence()) throw InputError(variants_path + ": expected a list of {name, set}");
  for (const auto& v : root) {
    if (!v.IsMap() || !v["name"] || !v["name"].IsScalar())
      throw InputError(variants_path + ": every entry needs a name");
    names.push_back(v["name"].Scalar());
  }
  return names;
}

/// Runs a program with an argument vector (posix_spawn, no shell) and waits for it. Returns its
/// exit status, 127 when it cannot be started, 128 + N when signal N ended it.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string trajectory_name(std::size_t variant, int pair) {
  return "v" + std::to_string(variant) + "-pair" + std::to_string(pair) + ".csv";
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

/// How a folder's summary came about: who wrote it, and whether it covers the whole run.
struct Provenance {
  std::string title;   ///< the scenario's name
  std::string writer;  ///< "uneven bench" or "uneven merge"
  bool complete = true;
  std::string why_incomplete;
};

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
       paired_section(summary) +
       "\nFiles: `runs.csv` (one row per pair and variant), `summary.csv`, `pairs.csv`, "
       "`config.yaml`, "
       "`variants.yaml`, `meta.yaml`.\n" +
       figure_links(dir);
  write_text_file(dir + "/report.md", s);
}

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

}  // namespace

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

void parse_shard(const std::string& text, int& k, int& n) {
  const auto parts = split(text, '/');
  const auto a = parts.size() == 2 ? parse_int(parts[0]) : std::nullopt;
  const auto b = parts.size() == 2 ? parse_int(parts[1]) : std::nullopt;
  if (!a || !b || *b < 1 || *a < 1 || *a > *b || *b > 1000000)
    throw InputError("--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/8");
  k = static_cast<int>(*a);
  n = static_cast<int>(*b);
}

int run_bench(const BenchOptions& o) {
  // From the start: a Ctrl-C while the map loads also ends with a resumable folder.
  g_interrupted.store(false);
  g_first_sigint_ns.store(0);
  struct RestoreSignal {
    void (*previous)(int);
    ~RestoreSignal() { std::signal(SIGINT, previous); }
  } restore{std::signal(SIGINT, on_sigint)};
  config::Scenario sc = config::load_scenario(o.scenario, o.config_file, o.sets);
  if (o.pairs > 0) {
    if (sc.pairs.kind != config::PairSource::Kind::kRandom)
      throw InputError("--pairs " + std::to_string(o.pairs) + ": " + sc.path +
                       " lists its pairs; --pairs sets the count of random pairs");
    sc.pairs.count = o.pairs;
  }
  const std::string dir =
      o.out.empty() ? "results/runs/" + sc.name + "-" + utc_now("%Y%m%d-%H%M%S") : o.out;
  const int jobs_cfg = o.jobs >= 0 ? o.jobs : sc.config.bench.jobs;
  const int jobs = resolve_jobs(jobs_cfg);  // 0: the CPUs this process may use

  // Maps: one per distinct mapping configuration, the base configuration's first (pairs are
  // drawn on it, CONTRACT.md section 6).
  std::vector<std::unique_ptr<MapBundle>> maps;
  auto map_for = [&](const config::Config& c) -> const MapBundle& {
    const std::string sig = mapping_signature(c);
    for (const auto& m : maps)
      if (m->signature == sig) return *m;
    auto m = std::make_unique<MapBundle>();
    m->signature = sig;
    pipeline::WorldOptions wo;
    wo.jobs = jobs;
    m->world = std::make_unique<pipeline::World>(sc.terrain, c, wo);
    const mapping::ObtainReport& rep = m->world->report();
    log::info("map          " + std::string(rep.built ? "built" : "loaded") + " " + rep.cache_path);
    for (const auto& line : m->world->describe()) log::debug(line);
    for (const auto& w : m->world->warnings()) log::warn(w);
    maps.push_back(std::move(m));
    return *maps.back();
  };
  const MapBundle& base = map_for(sc.config);
  std::vector<const MapBundle*> variant_maps;
  for (const auto& v : sc.variants) variant_maps.push_back(&map_for(v.config));

  const std::vector<PosePair> pairs = pipeline::scenario_pairs(sc, *base.world);

  // The folder: fresh, or resumed when it holds the same configuration.
  const std::string config_text = config::to_yaml(sc.config);
  const std::string variants_text = variants_yaml(sc.variants);
  const std::string pairs_csv_text = pairs_text(pairs);
  const std::string runs_path = dir + "/runs.csv";
  std::set<std::pair<std::string, int>> done;
  const bool resume = o.resume && fs::exists(dir + "/config.yaml");
  if (o.resume && !resume)  // a requeued job's first start: nothing to resume yet
    log::info("--resume: " + dir + " holds no run yet; starting it");
  if (resume) {
    for (const auto& [file, text] :
         {std::pair<std::string, std::string>{"config.yaml", config_text},
          {"variants.yaml", variants_text},
          {"pairs.csv", pairs_csv_text}}) {
      const std::string have =
          fs::exists(dir + "/" + file) ? read_file(dir + "/" + file) : std::string();
      if (have != text)
        throw InputError("--resume: " + dir + "/" + file + " differs from this run's (" +
                         first_difference(have, text) +
                         "); resume only with the same scenario, configuration and --set");
    }
    bool partial = false;
    const CsvTable runs = read_csv(runs_path, &partial);
    if (partial) {
      // A row cut by a kill: drop it so the pair runs again.
      const std::string text = read_file(runs_path);
      fs::resize_file(runs_path, text.find_last_of('\n') + 1);
      log::warn(runs_path +
                ": dropped an incomplete last row (the previous run was killed while writing it)");
    }
    if (!runs.rows.empty() && runs.header != metrics::record_columns())
      throw InputError("--resume: " + runs_path + " has other columns than this version writes");
    const int cv = runs.column("variant"), cp = runs.column("pair_id");
    for (const auto& r : runs.rows)
      done.insert({r[static_cast<std::size_t>(cv)],
                   static_cast<int>(parse_int(r[static_cast<std::size_t>(cp)]).value_or(-1))});
  } else {
    if (fs::exists(runs_path) && fs::file_size(runs_path) > 0)
      throw InputError(
          dir +
          " already holds a run (runs.csv); add --resume to continue it or choose another --out");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw RunError(dir + ": cannot create the results folder: " + ec.message());
    write_text_file(dir + "/config.yaml", config_text);
    write_text_file(dir + "/variants.yaml", variants_text);
    write_text_file(dir + "/pairs.csv", pairs_csv_text);
  }
  const bool save_trajectories = o.save_trajectories || o.plots;
  if (save_trajectories) {
    fs::create_directories(dir + "/trajectories");
    fs::create_directories(dir + "/tracking");
    mapping::export_ply(base.world->map(), base.world->frame(), 0.0, dir + "/map.ply");
  }
  const std::string started = utc_now();
  // The local frame of the base map: every pose in the folder is in the cloud's frame, this
  // origin is what the planner subtracted (CONTRACT.md section 12).
  const TerrainFrame& frame = base.world->frame();
  auto write_meta = [&](const std::string& ended, bool interrupted) {
    std::string m =
        "uneven_version: " + yaml_quote(version()) + "\ngit_commit: " + yaml_quote(git_commit()) +
        "\nhost: " + yaml_quote(host_name()) + "\ncpu: " + yaml_quote(cpu_model()) +
        "\ncommand: " + yaml_quote(o.command_line) + "\nscenario: " + yaml_quote(sc.path) +
        "\nterrain: " + yaml_quote(sc.terrain) +
        "\nfrontend_seed: " + std::to_string(sc.config.frontend.seed) +
        "\ntracking_seed: " + std::to_string(sc.config.tracking.seed) +
        "\npairs_seed: " + std::to_string(sc.pairs.seed) +
        "\npairs: " + std::to_string(pairs.size()) + "\nshard: \"" + std::to_string(o.shard_index) +
        "/" + std::to_string(o.shard_count) + "\"" + "\njobs: " + std::to_string(jobs) +
        "\nresumed: " + (resume ? "true" : "false") + "\nstart_time: " + started +
        "\nend_time: " + ended + "\ninterrupted: " + (interrupted ? "true" : "false") +
        "\norigin: " + list_text(frame.origin) + "\nmap_bounds: " + list_text(frame.bounds) +
        "\ncaches:\n";
    for (std::size_t i = 0; i < sc.variants.size(); ++i)
      m += "  - variant: " + yaml_quote(sc.variants[i].name) +
           "\n    identity: " + variant_maps[i]->world->report().identity +
           "\n    path: " + yaml_quote(variant_maps[i]->world->report().cache_path) + "\n";
    write_text_file(dir + "/meta.yaml", m);
  };
  write_meta("", false);

  struct Task {
    std::size_t variant;
    const PosePair* pair;
  };
  std::vector<Task> tasks;
  std::size_t skipped = 0;
  for (std::size_t v = 0; v < sc.variants.size(); ++v)
    for (const auto& p : pairs) {
      if (p.id % o.shard_count != o.shard_index - 1) continue;
      if (done.count({sc.variants[v].name, p.id})) {
        ++skipped;
        continue;
      }
      tasks.push_back({v, &p});
    }
  std::vector<std::string> names;
  for (const auto& v : sc.variants) names.push_back(v.name);

  std::FILE* runs = std::fopen(runs_path.c_str(), "ab");
  if (!runs) throw RunError(runs_path + ": cannot open for writing");
  if (std::ftell(runs) == 0) {
    std::string header;
    for (const auto& c : metrics::record_columns()) header += (header.empty() ? "" : ",") + c;
    header += "\n";
    std::fputs(header.c_str(), runs);
    std::fflush(runs);
  }
  log::info("bench        " + std::to_string(tasks.size()) + " rows to run (" +
            std::to_string(sc.variants.size()) + " variants x " + std::to_string(pairs.size()) +
            " pairs" +
            (o.shard_count > 1
                 ? ", shard " + std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)
                 : "") +
            (skipped ? ", " + std::to_string(skipped) + " already done" : "") + ") on " +
            std::to_string(jobs) + " threads -> " + dir);

  std::atomic<std::size_t> next{0};
  std::atomic<int> not_ok{0};
  std::mutex write_mutex;
  std::string write_error;
  std::size_t written = 0;
  Progress progress("bench", static_cast<std::int64_t>(tasks.size()));
  auto worker = [&]() {
    std::map<std::size_t, std::unique_ptr<frontend::FrontEnd>> front_ends;
    for (;;) {
      if (g_interrupted.load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      const Task& t = tasks[i];
      const config::Variant& v = sc.variants[t.variant];
      const MapBundle& m = *variant_maps[t.variant];
      pipeline::PairOutcome outcome;
      PairRecord& rec = outcome.record;
      try {
        auto& fe = front_ends[t.variant];
        if (!fe) fe = frontend::make_front_end(v.config, m.world->map());
        pipeline::PairOptions po;
        po.variant = v.name;
        po.deadline_s = v.config.bench.pair_timeout_s;
        po.keep_outputs = save_trajectories;
        outcome = pipeline::evaluate_pair(*m.world, v.config, *fe, *t.pair, po);
      } catch (const std::exception& e) {
        outcome = pipeline::PairOutcome{};
        rec.variant = v.name;
        rec.pair = *t.pair;
        rec.status = PlanStatus::kError;
        rec.message = std::string("unexpected error: ") + e.what();
      }
      if (save_trajectories && outcome.trajectory) {
        try {
          write_text_file(
              dir + "/trajectories/" + trajectory_name(t.variant, t.pair->id),
              metrics::trajectory_csv(*outcome.trajectory, m.world->map(), m.world->frame()));
          if (!outcome.tracking.log.empty())
            write_text_file(dir + "/tracking/" + trajectory_name(t.variant, t.pair->id),
                            metrics::tracking_csv(outcome.tracking, m.world->frame()));
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(write_mutex);
          if (write_error.empty()) write_error = e.what();
          g_interrupted.store(true);
        }
      }
      if (rec.status != PlanStatus::kOk) ++not_ok;
      const std::string line = metrics::to_csv_row(rec);
      {
        std::lock_guard<std::mutex> lock(write_mutex);
        if (std::fputs(line.c_str(), runs) < 0 || std::fflush(runs) != 0) {
          if (write_error.empty()) write_error = runs_path + ": write failed (disk full?)";
          g_interrupted.store(true);
          return;
        }
        ++written;
      }
      progress.set_note(std::to_string(not_ok.load()) + " not ok");
      progress.advance();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, tasks.size())));
       ++j)
    threads.emplace_back(worker);
  for (auto& th : threads) th.join();
  progress.finish();
  const bool closed = std::fclose(runs) == 0;
  if (!write_error.empty() || !closed)
    throw RunError((write_error.empty() ? runs_path + ": close failed (disk full?)" : write_error) +
                   "; " + std::to_string(written) + " rows of this session are in " + runs_path);
  const bool interrupted = g_interrupted.load();
  Provenance prov;
  prov.title = sc.name;
  prov.writer = "uneven bench";
  prov.complete = !interrupted && o.shard_count == 1;
  if (interrupted)
    prov.why_incomplete = "interrupted (" + std::to_string(written) + " of " +
                          std::to_string(tasks.size()) + " rows of this session written)";
  else if (o.shard_count > 1)
    prov.why_incomplete =
        "shard " + std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count) + " only";
  finish_folder(dir, names, prov);
  write_meta(utc_now(), interrupted);
  std::printf("results      %s: %zu rows written this session, %d not ok\n", dir.c_str(), written,
              not_ok.load());
  for (const auto& m : maps)
    if (const mapping::TileStore* tiles = m->world->map().tiles()) {
      const mapping::TileStats st = tiles->stats();
      std::printf(
          "tiles        %lld cells fitted in %lld new tiles, %lld tiles read back, %lld "
          "left memory; peak %.0f MB resident (mapping.memory_mb %g)\n",
          static_cast<long long>(st.cells_computed), static_cast<long long>(st.tiles_created),
          static_cast<long long>(st.tiles_loaded), static_cast<long long>(st.tiles_evicted),
          static_cast<double>(st.peak_resident_bytes) / 1048576.0,
          tiles->options().memory_bytes / 1048576.0);
    }
  if (interrupted) {
    std::fprintf(
        stderr,
        "interrupted: %zu of %zu rows done this session; the summary covers the rows written.\n"
        "resume with: uneven bench %s --out %s --resume\n",
        written, tasks.size(), shell_quote(o.scenario).c_str(), shell_quote(dir).c_str());
    return 130;
  }
  if (!o.ompl_log.empty()) write_ompl_log(dir, o.ompl_log);
  if (o.plots) {
    const char* py = std::getenv("UNEVEN_PYTHON");
    const char* scripts = std::getenv("UNEVEN_SCRIPTS_DIR");
    // The source tree's scripts, or the installed ones once the checkout is gone.
    std::string scripts_dir = scripts ? scripts : UNEVEN_SCRIPTS_DIR;
    if (!scripts && !fs::exists(scripts_dir + "/plot_run.py") && !installed_data_dir().empty())
      scripts_dir = installed_data_dir() + "/scripts";
    // An argument vector, no shell: the folder name may hold quotes, ';' or '$( )'.
    const std::vector<std::string> argv = {py ? py : "/usr/bin/python3",
                                           scripts_dir + "/plot_run.py", dir};
    const int rc = run_program(argv);
    if (rc != 0)
      throw RunError("--plots: " + argv[0] + " " + argv[1] + " on " + dir + " exited with " +
                     std::to_string(rc) + "; the results in " + dir +
                     " are complete, the figures are not");
    finish_folder(dir, names, prov);  // report.md with the figure links
  }
  const CsvTable summary = read_csv(dir + "/summary.csv");
  std::printf(
      "%s", metrics::markdown_table(summary, {"variant", "pairs", "success_rate", "plan_ms_mean",
                                              "plan_ms_p95", "kappa_mean", "tracking_error_mean_m"})
                .c_str());
  return 0;
}

int run_merge(const std::vector<std::string>& dirs, const std::string& out, bool allow_partial) {
  if (dirs.empty()) throw InputError("uneven merge: give the shard folders to merge");
  if (out.empty()) throw InputError("uneven merge: --out DIR is required");
  std::string config_text, variants_text, pairs_csv_text;
  CsvTable merged;
  std::map<std::pair<std::string, std::string>, std::string> seen;  // (variant, pair) -> folder
  for (const auto& d : dirs) {
    for (const char* f : {"config.yaml", "variants.yaml", "pairs.csv", "runs.csv"})
      if (!fs::exists(d + "/" + f)) throw InputError(d + ": not a results folder (no " + f + ")");
    const std::string c = read_file(d + "/config.yaml"), v = read_file(d + "/variants.yaml"),
                      p = read_file(d + "/pairs.csv");
    if (config_text.empty()) {
      config_text = c;
      variants_text = v;
      pairs_csv_text = p;
    } else {
      if (c != config_text)
        throw InputError(d + "/config.yaml differs from " + dirs[0] + "'s (" +
                         first_difference(config_text, c) + ")");
      if (v != variants_text) throw InputError(d + "/variants.yaml differs from " + dirs[0] + "'s");
      if (p != pairs_csv_text) throw InputError(d + "/pairs.csv differs from " + dirs[0] + "'s");
    }
    bool partial = false;
    const CsvTable t = read_csv(d + "/runs.csv", &partial);
    if (partial) log::warn(d + "/runs.csv: its last row is incomplete and is left out");
    if (t.rows.empty()) continue;
    if (merged.header.empty()) merged.header = t.header;
    if (t.header != merged.header)
      throw InputError(d + "/runs.csv: columns differ from the other folders'");
    const int cv = t.column("variant"), cp = t.column("pair_id");
    for (const auto& r : t.rows) {
      const auto key =
          std::make_pair(r[static_cast<std::size_t>(cv)], r[static_cast<std::size_t>(cp)]);
      if (seen.count(key))
        throw InputError(d + "/runs.csv: pair " + key.second + " of variant '" + key.first +
                         "' is also in " + seen[key] + " (shards overlap)");
      seen[key] = d;
      merged.rows.push_back(r);
    }
  }
  // Every member finished, and together they hold every shard of one split (CONTRACT.md 12).
  std::vector<std::string> problems;
  std::set<int> shards;
  int shard_count = 0;
  for (const auto& d : dirs) {
    const FolderState st = folder_state(d);
    if (!st.finished || st.interrupted || (st.merged && !st.complete))
      problems.push_back(d + ": " + st.why);
    if (st.merged) continue;
    if (shard_count == 0) shard_count = st.shard_count;
    if (st.shard_count != shard_count)
      throw InputError(d + ": shard " + std::to_string(st.shard_index) + "/" +
                       std::to_string(st.shard_count) + " does not belong to a split into " +
                       std::to_string(shard_count) + " (as " + dirs[0] + ")");
    shards.insert(st.shard_index);
  }
  std::string missing;
  for (int k = 1; k <= shard_count; ++k)
    if (!shards.count(k))
      missing +=
          (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(shard_count);
  if (!missing.empty()) problems.push_back("shards missing: " + missing);
  std::string why;
  for (const auto& p : problems) why += (why.empty() ? "" : "; ") + p;
  if (!why.empty() && !allow_partial)
    throw RunError("uneven merge: the set is incomplete (" + why +
                   "); merge every shard of finished runs, or give --allow-partial to merge "
                   "them marked complete: false");
  if (merged.header.empty()) merged.header = metrics::record_columns();
  const std::vector<std::string> names = variant_names(dirs[0] + "/variants.yaml");
  const int cv = merged.column("variant"), cp = merged.column("pair_id");
  auto rank = [&](const std::string& v) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), v) - names.begin());
  };
  std::sort(merged.rows.begin(), merged.rows.end(), [&](const auto& a, const auto& b) {
    const auto ra = rank(a[static_cast<std::size_t>(cv)]),
               rb = rank(b[static_cast<std::size_t>(cv)]);
    if (ra != rb) return ra < rb;
    return parse_int(a[static_cast<std::size_t>(cp)]).value_or(0) <
           parse_int(b[static_cast<std::size_t>(cp)]).value_or(0);
  });
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw RunError(out + ": cannot create the folder: " + ec.message());
  if (fs::exists(out + "/runs.csv"))
    throw InputError(out + " already holds runs.csv; merge into a new folder");
  write_text_file(out + "/config.yaml", config_text);
  write_text_file(out + "/variants.yaml", variants_text);
  write_text_file(out + "/pairs.csv", pairs_csv_text);
  metrics::write_csv(out + "/runs.csv", merged);
  std::string meta = "merged_from:\n";
  for (const auto& d : dirs) meta += "  - " + yaml_quote(d) + "\n";
  const YAML::Node first_meta = load_folder_yaml(dirs[0] + "/meta.yaml");
  const std::string scenario = first_meta["scenario"] && first_meta["scenario"].IsScalar()
                                   ? first_meta["scenario"].Scalar()
                                   : std::string();
  meta += "scenario: " + yaml_quote(scenario) + "\nmerged_at: " + utc_now() +
          "\ngit_commit: " + yaml_quote(git_commit()) +
          "\ncomplete: " + (why.empty() ? "true" : "false") + "\n";
  if (!why.empty()) meta += "missing: " + yaml_quote(why) + "\n";
  write_text_file(out + "/meta.yaml", meta);
  Provenance prov;
  prov.title =
      (scenario.empty() ? fs::path(out).filename().string() : fs::path(scenario).stem().string()) +
      " (merged from " + std::to_string(dirs.size()) + " folders)";
  prov.writer = "uneven merge";
  prov.complete = why.empty();
  prov.why_incomplete = why;
  finish_folder(out, names, prov);
  if (!why.empty()) log::warn("merged a partial set, marked complete: false: " + why);
  std::printf("merged       %zu folders, %zu rows -> %s\n", dirs.size(), merged.rows.size(),
              out.c_str());
  return 0;
}

}  // namespace uneven::bench
