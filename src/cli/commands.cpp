#include "commands.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"
#include "uneven/pipeline/evaluate.hpp"
#include "uneven/pipeline/outputs.hpp"
#include "uneven/pipeline/tools.hpp"
#include "uneven/pipeline/world.hpp"

namespace uneven::cli {
namespace {

/// Three comma-separated finite numbers; `what` says what was expected in the error.
std::array<double, 3> parse_triple(const std::string& text, const std::string& flag,
                                   const std::string& what) {
  const auto parts = split(text, ',');
  if (parts.size() != 3) throw InputError(flag + " '" + text + "': expected " + what);
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto d = parse_double(parts[i]);
    if (!d || !std::isfinite(*d))
      throw InputError(flag + " '" + text + "': '" + trim(parts[i]) + "' is not a finite number");
    v[i] = *d;
  }
  return v;
}

/// "X,Y,YAW" in the cloud's frame (metres and radians).
Pose2 parse_pose(const std::string& text, const std::string& flag) {
  const auto v = parse_triple(text, flag, "X,Y,YAW (three numbers, metres and radians)");
  if (const std::string hint = yaw_hint(v[2]); !hint.empty()) log::warn(flag + ": " + hint);
  return {v[0], v[1], v[2]};
}

}  // namespace

int run_map(const CommonOptions& common, const MapOptions& o) {
  if (o.terrain.empty())
    throw InputError(
        "uneven map: --terrain FILE is required (a .pcd/.ply/.las cloud or a scenario .yaml)");
  if (o.rebuild && o.no_rebuild)
    throw InputError("uneven map: --rebuild and --no-rebuild exclude each other");
  if (!o.query.empty() && o.out.empty())
    throw InputError("uneven map: --query needs --out VALUES.csv");
  if (o.query.empty() && !o.out.empty())
    throw InputError("uneven map: --out needs --query POSES.csv");
  if (!std::isfinite(o.yaw)) throw InputError("uneven map: --yaw must be finite");
  config::Config cfg;
  std::string terrain = o.terrain;
  if (config::is_yaml_path(o.terrain)) {
    const config::Scenario sc = config::load_scenario(o.terrain, common.config_file, common.sets);
    cfg = sc.config;
    terrain = sc.terrain;
  } else {
    cfg = config::load_config(common.config_file, common.sets);
  }
  pipeline::WorldOptions wo;
  wo.cache_path = o.cache;
  wo.rebuild = o.rebuild;
  wo.no_rebuild = o.no_rebuild;
  wo.jobs = o.jobs >= 0 ? o.jobs : cfg.bench.jobs;
  const pipeline::World world(terrain, cfg, wo);
  for (const auto& line : world.describe()) std::printf("%s\n", line.c_str());
  for (const auto& w : world.warnings()) log::warn(w);
  if (o.prebuild_tiles)
    std::printf("%s\n", pipeline::prebuild_tiles(world, cfg.mapping, wo.jobs).c_str());
  if (!o.query.empty()) {
    const std::size_t n = pipeline::write_map_queries(world, o.query, o.out);
    std::printf("query        %zu poses -> %s\n", n, o.out.c_str());
  }
  if (!o.export_ply.empty()) {
    pipeline::export_map_ply(world, o.yaw, o.export_ply);
    std::printf("export       yaw %g rad -> %s\n", o.yaw, o.export_ply.c_str());
  }
  return 0;
}

int run_scene_generate(const CommonOptions&, const SceneOptions& o) {
  if (o.out.empty())
    throw InputError(
        "uneven scene generate: --out FILE.pcd|FILE.ply|FILE.las|FILE.tif is required");
  pipeline::GeneratedScene g;
  g.kind = o.kind;
  g.seed = o.seed;
  g.size_m = o.size_m;
  g.density = o.density;
  g.tilt_rad = o.tilt_rad;
  if (!o.origin.empty())
    g.origin = parse_triple(o.origin, "--origin", "X,Y,Z (three numbers, metres)");
  g.rotate_rad = o.rotate_rad;
  g.path = o.out;
  g.ascii = o.ascii;
  g.epsg = o.epsg;
  const std::size_t points = pipeline::write_generated_scene(g);
  std::printf("scene        %s, seed %llu, %.2f x %.2f m, %zu points -> %s\n", o.kind.c_str(),
              o.seed, o.size_m, o.size_m, points, o.out.c_str());
  return 0;
}

int run_scene_tile(const CommonOptions&, const TileOptions& o) {
  pipeline::TiledScene t;
  t.terrain = o.terrain;
  int nx = 0, ny = 0;
  char extra = 0;
  if (std::sscanf(o.tiles.c_str(), "%d,%d%c", &nx, &ny, &extra) != 2)
    throw InputError("--tiles: expected NX,NY (two whole numbers), got '" + o.tiles + "'");
  t.nx = nx;
  t.ny = ny;
  if (!o.origin.empty())
    t.origin = parse_triple(o.origin, "--origin", "X,Y,Z (three numbers, metres)");
  t.rotate_rad = o.rotate_rad;
  t.path = o.out;
  t.ascii = o.ascii;
  const std::size_t points = pipeline::write_tiled_scene(t);
  std::printf("scene        %s tiled %d x %d, rotated %g rad, %zu points -> %s\n",
              o.terrain.c_str(), nx, ny, o.rotate_rad, points, o.out.c_str());
  return 0;
}

int run_plan(const CommonOptions& common, const PlanOptions& o) {
  const bool explicit_pose = !o.start.empty() || !o.goal.empty();
  if (explicit_pose && (o.start.empty() || o.goal.empty()))
    throw InputError("uneven plan: --start and --goal go together");
  if (explicit_pose && o.pair >= 0)
    throw InputError("uneven plan: give --pair or --start/--goal, not both");
  const config::Scenario sc = config::load_scenario(o.scenario, common.config_file, common.sets);
  std::optional<PosePair> explicit_pair;
  if (explicit_pose) {
    PosePair pair;
    pair.start = parse_pose(o.start, "--start");
    pair.goal = parse_pose(o.goal, "--goal");
    if (std::hypot(pair.goal.x - pair.start.x, pair.goal.y - pair.start.y) < 1e-9 &&
        std::abs(wrap_angle(pair.goal.yaw - pair.start.yaw)) < 1e-9)
      throw InputError("uneven plan: --start equals --goal");
    explicit_pair = pair;
  }
  pipeline::WorldOptions wo;
  wo.jobs = sc.config.bench.jobs;
  const pipeline::World world(sc.terrain, sc.config, wo);
  const PosePair pair = pipeline::choose_pair(sc, world, explicit_pair, o.pair);
  pipeline::PairOptions po;
  po.deadline_s = sc.config.bench.pair_timeout_s;
  po.keep_outputs = true;
  const pipeline::PairOutcome outcome =
      pipeline::evaluate_pair(world, sc.config, *world.make_method(sc.config), pair, po);
  const std::string dir =
      o.out.empty() ? "results/runs/" + sc.name + "-plan-" + utc_now("%Y%m%d-%H%M%S") : o.out;
  pipeline::write_plan_folder(dir, sc.config, world, outcome);
  for (const auto& line : pipeline::describe_plan(outcome, sc.config))
    std::printf("%s\n", line.c_str());
  std::printf("written      %s/{metrics.csv,trajectory.csv,tracking.csv,path.csv,config.yaml}\n",
              dir.c_str());
  return outcome.record.status == PlanStatus::kOk ? 0 : 1;
}

int run_track(const CommonOptions& common, const TrackOptions& o) {
  const config::Scenario sc = config::load_scenario(o.scenario, common.config_file, common.sets);
  pipeline::WorldOptions wo;
  wo.jobs = sc.config.bench.jobs;
  const pipeline::World world(sc.terrain, sc.config, wo);
  std::size_t samples = 0;
  const pipeline::TrajectoryOutcome out =
      pipeline::evaluate_trajectory_file(world, sc.config, o.trajectory, &samples);
  const std::string dir =
      o.out.empty() ? "results/runs/" + sc.name + "-track-" + utc_now("%Y%m%d-%H%M%S") : o.out;
  pipeline::write_track_folder(dir, sc.config, world, out);
  for (const auto& line : pipeline::describe_track(out, o.trajectory, samples))
    std::printf("%s\n", line.c_str());
  std::printf("written      %s/{metrics.csv,tracking.csv,config.yaml}\n", dir.c_str());
  return out.tracking.status == PlanStatus::kOk ? 0 : 1;
}

namespace {

std::string cache_dir_of(const CommonOptions& common, const CacheOptions& o) {
  if (!o.dir.empty()) return o.dir;
  return pipeline::cache_folder_of("",
                                   config::load_config(common.config_file, common.sets).mapping);
}

std::string megabytes(std::uintmax_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

int run_cache_list(const CommonOptions& common, const CacheOptions& o) {
  const std::string dir = cache_dir_of(common, o);
  const auto caches = pipeline::list_caches(dir);
  std::uintmax_t total = 0;
  for (const auto& c : caches) {
    total += c.bytes;
    std::printf("%10s  %6.1f days  %s  %s\n", megabytes(c.bytes).c_str(), c.age_days,
                c.path.substr(c.path.find_last_of('/') + 1).c_str(), c.summary.c_str());
  }
  std::printf("cache        %s: %zu caches, %s (least recently used first)\n", dir.c_str(),
              caches.size(), megabytes(total).c_str());
  return 0;
}

int run_cache_clean(const CommonOptions& common, const CacheOptions& o) {
  if (!o.all && o.older_than_days < 0)
    throw InputError("uneven cache clean: give --older-than DAYS or --all");
  const std::string dir = cache_dir_of(common, o);
  std::uintmax_t total = 0;
  const auto removed = pipeline::clean_caches(dir, o.older_than_days, o.all);
  for (const auto& c : removed) total += c.bytes;
  std::printf("cache        %s: removed %zu files, %s\n", dir.c_str(), removed.size(),
              megabytes(total).c_str());
  return 0;
}

}  // namespace uneven::cli
