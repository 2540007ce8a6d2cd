// uneven: command-line entry point. Parses arguments (CLI11) and calls the commands; maps
// errors to exit statuses: 0 success, 1 a check or run failed, 2 usage or input error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "uneven/bench/check.hpp"
#include "uneven/bench/runner.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/install.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/version.hpp"

namespace {

struct Verbosity {
  bool quiet = false, verbose = false;
};

/// Adds the options every command accepts.
void add_common(CLI::App* app, uneven::cli::CommonOptions& common, Verbosity& v) {
  app->add_option("--config", common.config_file,
                  "Base configuration file (default: the built-in defaults, identical to "
                  "configs/default.yaml)");
  app->add_option("--set", common.sets, "Override a configuration key: KEY=VALUE (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  app->add_flag("--quiet", v.quiet, "Only print errors");
  app->add_flag("--verbose", v.verbose, "Print debug messages");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "uneven: trajectory planning and benchmarking for car-like robots on uneven terrain"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("uneven ") + uneven::version() + " (commit " +
                                        uneven::git_commit() + ")");
  uneven::cli::CommonOptions common;
  Verbosity verbosity;

  // map
  uneven::cli::MapOptions map_opt;
  auto* map = app.add_subcommand("map", "Build or load the terrain pose mapping (cached)");
  add_common(map, common, verbosity);
  map->add_option("--terrain", map_opt.terrain,
                  "Terrain cloud (.pcd/.ply/.las/.xyz) or scenario (.yaml)")
      ->required();
  map->add_option("--cache", map_opt.cache,
                  "Cache file (default: ${XDG_CACHE_HOME:-~/.cache}/uneven/<identity>.map)");
  map->add_flag("--rebuild", map_opt.rebuild, "Build even when a valid cache exists");
  map->add_flag("--no-rebuild", map_opt.no_rebuild,
                "Fail (exit 2) instead of building when the cache is absent, stale or corrupt");
  map->add_option("--jobs", map_opt.jobs, "Construction threads (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  map->add_option("--query", map_opt.query, "Poses to evaluate: CSV with columns x,y,yaw");
  map->add_option("--out", map_opt.out,
                  "Values of --query: x,y,yaw,z,zb_x,zb_y,zb_z,sigma,traversable,in_map");
  map->add_option("--export-ply", map_opt.export_ply,
                  "Write the map at --yaw as a PLY cloud (z, normal, sigma, traversable per cell)");
  map->add_option("--yaw", map_opt.yaw, "Yaw for --export-ply [rad] (default 0)");
  map->add_flag("--prebuild-tiles", map_opt.prebuild_tiles,
                "A map beyond mapping.memory_mb is tiled: compute every tile file now, so that "
                "later runs only load them");

  // scene generate
  uneven::cli::SceneOptions scene_opt;
  auto* scene = app.add_subcommand("scene", "Synthetic terrains");
  scene->require_subcommand(1);
  auto* generate =
      scene->add_subcommand("generate", "Write a deterministic synthetic terrain cloud");
  add_common(generate, common, verbosity);
  generate->add_option("--kind", scene_opt.kind, "hills | crater | ramps | rough | plane")
      ->capture_default_str();
  generate->add_option("--seed", scene_opt.seed, "Random seed")->capture_default_str();
  generate->add_option("--size", scene_opt.size_m, "Edge of the square terrain [m]")
      ->capture_default_str();
  generate->add_option("--density", scene_opt.density, "Points per square metre")
      ->capture_default_str();
  generate->add_option("--tilt", scene_opt.tilt_rad, "Plane slope about the y axis [rad]")
      ->capture_default_str();
  generate->add_option("--origin", scene_opt.origin,
                       "Write in a georeferenced frame: X,Y,Z added to every point [m] "
                       "(coordinates then stored as doubles)");
  generate
      ->add_option("--rotate", scene_opt.rotate_rad,
                   "Rotate the scene about its centre before --origin [rad]")
      ->capture_default_str();
  generate
      ->add_option("--epsg", scene_opt.epsg,
                   "GeoTIFF output: the CRS as an EPSG code, e.g. 32632 (UTM 32N); 0 = none")
      ->capture_default_str();
  generate
      ->add_option("--out", scene_opt.out,
                   "Output file: .pcd, .ply, .las (LAS 1.4, 1 mm, class 2) or .tif (GeoTIFF "
                   "elevation model, pixels of 1/sqrt(density) m)")
      ->required();
  generate->add_flag("--ascii", scene_opt.ascii, "Write ASCII instead of binary");
  uneven::cli::TileOptions tile_opt;
  auto* tile = scene->add_subcommand(
      "tile",
      "Tile a cloud into a field: mirrored copies that meet at their edges, rotated and "
      "shifted (doubles written)");
  add_common(tile, common, verbosity);
  tile->add_option("--terrain", tile_opt.terrain, "The cloud to tile")->required();
  tile->add_option("--tiles", tile_opt.tiles, "NX,NY copies along x and y")->capture_default_str();
  tile->add_option("--rotate", tile_opt.rotate_rad, "Rotate the whole about its centre [rad]")
      ->capture_default_str();
  tile->add_option("--origin", tile_opt.origin,
                   "X,Y,Z added to every point: the whole's centre lands at X, Y [m]");
  tile->add_option("--out", tile_opt.out, "Output file: .pcd, .ply or .las")->required();
  tile->add_flag("--ascii", tile_opt.ascii, "Write ASCII instead of binary");

  uneven::cli::PlanOptions plan_opt;
  auto* plan = app.add_subcommand("plan", "Plan one start-goal pair: front end, then back end");
  add_common(plan, common, verbosity);
  plan->add_option("scenario", plan_opt.scenario, "Scenario YAML")->required();
  plan->add_option("--pair", plan_opt.pair, "Pair id of the scenario (default 0)")
      ->check(CLI::NonNegativeNumber);
  plan->add_option("--start", plan_opt.start, "Start pose X,Y,YAW [m, m, rad]");
  plan->add_option("--goal", plan_opt.goal, "Goal pose X,Y,YAW [m, m, rad]");
  plan->add_option("--out", plan_opt.out,
                   "Output folder (default results/runs/<scenario>-plan-<time>)");

  std::string scenario, out_dir, thresholds, trajectory, shard, ompl_log;
  std::vector<std::string> merge_dirs;
  int jobs = -1;
  bool resume = false, save_traj = false, plots = false;
  auto* bench = app.add_subcommand(
      "bench",
      "Run a scenario's pairs through every variant and write metrics (runs.csv, summary.csv)");
  add_common(bench, common, verbosity);
  bench->add_option("scenario", scenario, "Scenario YAML (default: scenes/default.yaml)");
  bench->add_option("--out", out_dir, "Results folder");
  bench
      ->add_option("--jobs", jobs,
                   "Parallel pairs (default bench.jobs; 0 = the CPUs this process may use)")
      ->check(CLI::Range(0, 1024));
  bench->add_flag("--resume", resume,
                  "Skip pairs already in --out (a folder with no run yet: start it)");
  int pairs = -1;
  bench->add_option("--pairs", pairs, "Number of random pairs (overrides the scenario's count)")
      ->check(CLI::Range(1, 10000000));
  bench->add_option("--shard", shard, "K/N: run pairs with pair_id mod N == K-1");
  bench->add_flag("--save-trajectories", save_traj, "Write each trajectory");
  bench->add_flag("--plots", plots,
                  "Make figures (scripts/plot_run.py; implies --save-trajectories)");
  bench->add_option(
      "--ompl-log", ompl_log,
      "Also write the run as an OMPL benchmark log (ompl_benchmark_statistics, Planner Arena)");
  auto* check =
      app.add_subcommand("check", "Gate a results folder on thresholds: exit 1 when any fails");
  add_common(check, common, verbosity);
  check->add_option("results", out_dir, "Results folder or summary CSV")->required();
  check->add_option("--thresholds", thresholds, "Thresholds YAML");
  std::string baseline;
  check->add_option("--baseline", baseline,
                    "Results folder that {min_ratio: R} / {max_ratio: R} thresholds compare with");
  bool allow_partial = false;
  check->add_flag("--allow-partial", allow_partial,
                  "Check an incomplete folder (interrupted, one shard, a partial merge) too");
  auto* merge =
      app.add_subcommand("merge", "Merge shard folders into one with a recomputed summary");
  add_common(merge, common, verbosity);
  merge->add_option("dirs", merge_dirs, "Shard folders")->required();
  merge->add_option("--out", out_dir, "Merged folder");
  merge->add_flag("--allow-partial", allow_partial,
                  "Merge an incomplete set (missing shards, interrupted members), marked "
                  "complete: false");
  uneven::cli::CacheOptions cache_opt;
  auto* cache = app.add_subcommand("cache", "List or clean the mapping caches");
  cache->require_subcommand(1);
  auto* cache_list = cache->add_subcommand("list", "The caches, least recently used first");
  add_common(cache_list, common, verbosity);
  cache_list->add_option("--dir", cache_opt.dir,
                         "Cache folder (default mapping.cache_dir, else ~/.cache/uneven)");
  auto* cache_clean = cache->add_subcommand("clean", "Remove unused or all caches");
  add_common(cache_clean, common, verbosity);
  cache_clean->add_option("--dir", cache_opt.dir,
                          "Cache folder (default mapping.cache_dir, else ~/.cache/uneven)");
  cache_clean
      ->add_option("--older-than", cache_opt.older_than_days,
                   "Remove caches unused for more than this many days")
      ->check(CLI::NonNegativeNumber);
  cache_clean->add_flag("--all", cache_opt.all, "Remove every cache");
  auto* track = app.add_subcommand(
      "track", "Drive a trajectory CSV with the simulated robot and MPC; report its metrics");
  add_common(track, common, verbosity);
  track->add_option("scenario", scenario, "Scenario YAML")->required();
  track->add_option("--trajectory", trajectory, "Trajectory CSV (t,x,y,yaw at least)")->required();
  track->add_option("--out", out_dir, "Output folder");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (verbosity.quiet && verbosity.verbose) {
    std::fprintf(stderr, "error: --quiet and --verbose exclude each other\n");
    return 2;
  }
  uneven::log::set_level(verbosity.quiet     ? uneven::log::Level::kError
                         : verbosity.verbose ? uneven::log::Level::kDebug
                                             : uneven::log::Level::kInfo);
  try {
    if (map->parsed()) return uneven::cli::run_map(common, map_opt);
    if (cache_list->parsed()) return uneven::cli::run_cache_list(common, cache_opt);
    if (cache_clean->parsed()) return uneven::cli::run_cache_clean(common, cache_opt);
    if (generate->parsed()) return uneven::cli::run_scene_generate(common, scene_opt);
    if (tile->parsed()) return uneven::cli::run_scene_tile(common, tile_opt);
    if (plan->parsed()) return uneven::cli::run_plan(common, plan_opt);
    if (bench->parsed()) {
      uneven::bench::BenchOptions b;
      // The bundled default: from a source checkout, or the installed copy.
      b.scenario = scenario.empty() ? uneven::shipped_file("scenes/default.yaml") : scenario;
      b.config_file = common.config_file;
      b.sets = common.sets;
      b.out = out_dir;
      b.jobs = jobs;
      b.pairs = pairs;
      b.resume = resume;
      if (!shard.empty()) uneven::bench::parse_shard(shard, b.shard_index, b.shard_count);
      b.save_trajectories = save_traj;
      b.plots = plots;
      b.ompl_log = ompl_log;
      for (int i = 0; i < argc; ++i) b.command_line += (i ? " " : "") + std::string(argv[i]);
      return uneven::bench::run_bench(b);
    }
    if (check->parsed()) {
      const auto outcome =
          uneven::bench::check_results(out_dir, thresholds, allow_partial, baseline);
      if (!outcome.complete)
        std::fprintf(stderr, "[warning] %s is incomplete (%s): checked as --allow-partial asks\n",
                     out_dir.c_str(), outcome.why_incomplete.c_str());
      std::printf("%s%d passed, %d failed\n", outcome.table.c_str(), outcome.passed,
                  outcome.failed);
      return outcome.failed > 0 ? 1 : 0;
    }
    if (merge->parsed()) return uneven::bench::run_merge(merge_dirs, out_dir, allow_partial);
    if (track->parsed()) return uneven::cli::run_track(common, {scenario, trajectory, out_dir});
  } catch (const uneven::InputError& e) {
    uneven::log::error(e.what());
    return 2;
  } catch (const uneven::RunError& e) {
    uneven::log::error(e.what());
    return 1;
  } catch (const std::exception& e) {
    uneven::log::error(std::string("internal error: ") + e.what());
    return 1;
  }
  return 2;
}
