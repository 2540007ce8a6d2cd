// uneven bench: a scenario's pairs through every variant on a pool of threads, each finished row
// flushed to runs.csv; resume, shards, the folder's files, the summary and the plotting call.
#include "uneven/bench/runner.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "folder_text.hpp"
#include "report.hpp"
#include "signals.hpp"
#include "spawn.hpp"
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
#include "uneven/mapping/components.hpp"
#include "uneven/methods/method.hpp"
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

/// The files that identify a run, with the text this run writes into them.
using FolderFiles = std::vector<std::pair<std::string, std::string>>;

/// A resumed folder: checks that its identifying files are this run's, drops a row cut by a kill
/// and returns the (variant, pair id) rows already written.
std::set<std::pair<std::string, int>> rows_done(const std::string& dir, const FolderFiles& files) {
  for (const auto& [file, text] : files) {
    const std::string have =
        fs::exists(dir + "/" + file) ? read_file(dir + "/" + file) : std::string();
    if (have != text)
      throw InputError("--resume: " + dir + "/" + file + " differs from this run's (" +
                       first_difference(have, text) +
                       "); resume only with the same scenario, configuration and --set");
  }
  const std::string runs_path = dir + "/runs.csv";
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
  std::set<std::pair<std::string, int>> done;
  const int cv = runs.column("variant"), cp = runs.column("pair_id");
  for (const auto& r : runs.rows)
    done.insert({r[static_cast<std::size_t>(cv)],
                 static_cast<int>(parse_int(r[static_cast<std::size_t>(cp)]).value_or(-1))});
  return done;
}

/// A fresh folder: refuses one that holds a run, creates it and writes the identifying files.
void start_folder(const std::string& dir, const FolderFiles& files) {
  const std::string runs_path = dir + "/runs.csv";
  if (fs::exists(runs_path) && fs::file_size(runs_path) > 0)
    throw InputError(
        dir +
        " already holds a run (runs.csv); add --resume to continue it or choose another --out");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError(dir + ": cannot create the results folder: " + ec.message());
  for (const auto& [file, text] : files) write_text_file(dir + "/" + file, text);
}

/// runs.csv opened for appending (header first when empty): each row is written and flushed
/// whole under a lock, so a kill leaves every finished row readable. The first failure is kept
/// and reported by close().
class RowSink {
 public:
  explicit RowSink(std::string path) : path_(std::move(path)) {
    file_ = std::fopen(path_.c_str(), "ab");
    if (!file_) throw RunError(path_ + ": cannot open for writing");
    if (std::ftell(file_) == 0) {
      std::string header;
      for (const auto& c : metrics::record_columns()) header += (header.empty() ? "" : ",") + c;
      write_line(header + "\n");
    }
  }
  RowSink(const RowSink&) = delete;
  RowSink& operator=(const RowSink&) = delete;
  ~RowSink() {
    if (file_) std::fclose(file_);
  }

  /// Appends one row; false (and a stop request) when the write failed.
  bool write(const PairRecord& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!write_line(metrics::to_csv_row(r))) {
      fail(path_ + ": write failed (disk full?)");
      return false;
    }
    ++written_;
    return true;
  }
  /// Records a failure beside the rows (a trajectory file that could not be written).
  void fail(const std::string& why) {
    if (error_.empty()) error_ = why;
    request_stop();
  }
  std::size_t written() const { return written_; }
  /// Closes the file; throws RunError naming the first failure and the rows that are safe.
  void close() {
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!error_.empty() || !closed)
      throw RunError((error_.empty() ? path_ + ": close failed (disk full?)" : error_) + "; " +
                     std::to_string(written_) + " rows of this session are in " + path_);
  }

 private:
  bool write_line(const std::string& line) {
    return std::fputs(line.c_str(), file_) >= 0 && std::fflush(file_) == 0;
  }
  std::string path_;
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
  std::string error_;
  std::size_t written_ = 0;
};

void print_tile_stats(const mapping::TerrainMap& map) {
  const mapping::TileStore* tiles = map.tiles();
  if (!tiles) return;
  const mapping::TileStats st = tiles->stats();
  std::printf(
      "tiles        %lld cells fitted in %lld new tiles, %lld tiles read back, %lld "
      "left memory; peak %.0f MB resident (mapping.memory_mb %g)\n",
      static_cast<long long>(st.cells_computed), static_cast<long long>(st.tiles_created),
      static_cast<long long>(st.tiles_loaded), static_cast<long long>(st.tiles_evicted),
      static_cast<double>(st.peak_resident_bytes) / 1048576.0,
      tiles->options().memory_bytes / 1048576.0);
}

/// scripts/plot_run.py on a finished folder (UNEVEN_PYTHON, UNEVEN_SCRIPTS_DIR override where).
void run_plot_script(const std::string& dir) {
  const char* py = std::getenv("UNEVEN_PYTHON");
  const char* scripts = std::getenv("UNEVEN_SCRIPTS_DIR");
  // The source tree's scripts, or the installed ones once the checkout is gone.
  std::string scripts_dir = scripts ? scripts : UNEVEN_SCRIPTS_DIR;
  if (!scripts && !fs::exists(scripts_dir + "/plot_run.py") && !installed_data_dir().empty())
    scripts_dir = installed_data_dir() + "/scripts";
  // An argument vector, no shell: the folder name may hold quotes, ';' or '$( )'.
  const std::vector<std::string> argv = {py ? py : "/usr/bin/python3", scripts_dir + "/plot_run.py",
                                         dir};
  const int rc = run_program(argv);
  if (rc != 0)
    throw RunError("--plots: " + argv[0] + " " + argv[1] + " on " + dir + " exited with " +
                   std::to_string(rc) + "; the results in " + dir +
                   " are complete, the figures are not");
}

/// One row: the pair through the pipeline with the variant's configuration (the thread's method
/// made on first use). An exception becomes an `error` row, so the batch carries on.
pipeline::PairOutcome evaluate_task(const config::Variant& v, const pipeline::World& world,
                                    std::unique_ptr<methods::Method>& method, const PosePair& pair,
                                    bool keep_outputs) {
  try {
    if (!method) method = world.make_method(v.config);
    pipeline::PairOptions po;
    po.variant = v.name;
    po.deadline_s = v.config.bench.pair_timeout_s;
    po.keep_outputs = keep_outputs;
    return pipeline::evaluate_pair(world, v.config, *method, pair, po);
  } catch (const std::exception& e) {
    pipeline::PairOutcome outcome;
    outcome.record.variant = v.name;
    outcome.record.method = methods::method_name(v.config.method);
    outcome.record.pair = pair;
    outcome.record.status = PlanStatus::kError;
    outcome.record.message = std::string("unexpected error: ") + e.what();
    return outcome;
  }
}

/// trajectories/ and tracking/ files of one row (--save-trajectories), cloud frame.
void save_outputs(const std::string& dir, std::size_t variant, const pipeline::PairOutcome& out,
                  const TerrainFrame& frame) {
  const std::string name = trajectory_name(variant, out.record.pair.id);
  write_text_file(dir + "/trajectories/" + name, metrics::trajectory_csv(out.dense, frame));
  if (!out.tracking.log.empty())
    write_text_file(dir + "/tracking/" + name, metrics::tracking_csv(out.tracking, frame));
}

/// The worlds of a run: one per distinct mapping configuration, built on first request (the
/// base configuration's first: pairs are drawn on it, CONTRACT.md section 6).
class Worlds {
 public:
  Worlds(std::string terrain, int jobs) : terrain_(std::move(terrain)), jobs_(jobs) {}
  const MapBundle& for_config(const config::Config& c) {
    const std::string sig = mapping_signature(c);
    for (const auto& m : maps_)
      if (m->signature == sig) return *m;
    auto m = std::make_unique<MapBundle>();
    m->signature = sig;
    pipeline::WorldOptions wo;
    wo.jobs = jobs_;
    m->world = std::make_unique<pipeline::World>(terrain_, c, wo);
    const mapping::ObtainReport& rep = m->world->report();
    log::info("map          " + std::string(rep.built ? "built" : "loaded") + " " + rep.cache_path);
    for (const auto& line : m->world->describe()) log::debug(line);
    for (const auto& w : m->world->warnings()) log::warn(w);
    maps_.push_back(std::move(m));
    return *maps_.back();
  }
  const std::vector<std::unique_ptr<MapBundle>>& all() const { return maps_; }

 private:
  std::string terrain_;
  int jobs_;
  std::vector<std::unique_ptr<MapBundle>> maps_;
};

}  // namespace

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
  const SigintScope sigint;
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
  Worlds maps(sc.terrain, jobs);
  const MapBundle& base = maps.for_config(sc.config);
  std::vector<const MapBundle*> variant_maps;
  for (const auto& v : sc.variants) variant_maps.push_back(&maps.for_config(v.config));

  const std::vector<PosePair> pairs = pipeline::scenario_pairs(sc, *base.world);

  // The folder: fresh, or resumed when it holds the same configuration.
  const std::string config_text = config::to_yaml(sc.config);
  const std::string variants_text = variants_yaml(sc.variants);
  const std::string pairs_csv_text = pairs_text(pairs);
  const std::string runs_path = dir + "/runs.csv";
  const bool resume = o.resume && fs::exists(dir + "/config.yaml");
  if (o.resume && !resume)  // a requeued job's first start: nothing to resume yet
    log::info("--resume: " + dir + " holds no run yet; starting it");
  const FolderFiles identifying = {{"config.yaml", config_text},
                                   {"variants.yaml", variants_text},
                                   {"pairs.csv", pairs_csv_text}};
  std::set<std::pair<std::string, int>> done;
  if (resume)
    done = rows_done(dir, identifying);
  else
    start_folder(dir, identifying);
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

  RowSink sink(runs_path);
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
  Progress progress("bench", static_cast<std::int64_t>(tasks.size()));
  auto worker = [&]() {
    std::map<std::size_t, std::unique_ptr<methods::Method>> methods_of_variant;
    for (;;) {
      if (stop_requested()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      const Task& t = tasks[i];
      const config::Variant& v = sc.variants[t.variant];
      const MapBundle& m = *variant_maps[t.variant];
      auto& method = methods_of_variant[t.variant];
      const pipeline::PairOutcome outcome =
          evaluate_task(v, *m.world, method, *t.pair, save_trajectories);
      const PairRecord& rec = outcome.record;
      if (save_trajectories && !outcome.dense.empty()) {
        try {
          save_outputs(dir, t.variant, outcome, m.world->frame());
        } catch (const std::exception& e) {
          sink.fail(e.what());
        }
      }
      if (rec.status != PlanStatus::kOk) ++not_ok;
      if (!sink.write(rec)) return;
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
  sink.close();
  const std::size_t written = sink.written();
  const bool interrupted = stop_requested();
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
  for (const auto& m : maps.all()) print_tile_stats(m->world->map());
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
    run_plot_script(dir);
    finish_folder(dir, names, prov);  // report.md with the figure links
  }
  const CsvTable summary = read_csv(dir + "/summary.csv");
  std::printf(
      "%s", metrics::markdown_table(summary, {"variant", "pairs", "success_rate", "plan_ms_mean",
                                              "plan_ms_p95", "kappa_mean", "tracking_error_mean_m"})
                .c_str());
  return 0;
}

}  // namespace uneven::bench
