#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/csv.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/text.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/metrics/record.hpp"
#include "uneven/pipeline/evaluate.hpp"
#include "uneven/pipeline/world.hpp"
#include "uneven/terrain/scene.hpp"
#include "uneven/tracking/reference.hpp"
#include "uneven/tracking/track.hpp"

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

/// Reads `x,y,yaw` rows (header required, any column order, extra columns ignored).
std::vector<Pose2> read_query_poses(const std::string& path) {
  std::vector<Pose2> poses;
  for (const auto& v : parse_numeric_csv(read_file(path), path, {"x", "y", "yaw"}).values)
    poses.push_back({v[0], v[1], v[2]});
  return poses;
}

/// Values of the map at poses given in the cloud's frame; positions and heights written in it.
void write_query_values(const pipeline::World& world, const std::vector<Pose2>& poses,
                        const std::string& path) {
  const mapping::TerrainMap& map = world.map();
  const TerrainFrame& frame = world.frame();
  std::ofstream out(path);
  if (!out) throw RunError(path + ": cannot create output file");
  out << "x,y,yaw,z,zb_x,zb_y,zb_z,sigma,traversable,in_map\n";
  int off = 0;
  char buf[512];
  for (const auto& w : poses) {
    const Pose2 p = frame.to_local(w);
    mapping::TerrainSample s;
    if (!map.sample(p.x, p.y, p.yaw, s)) {
      ++off;
      std::snprintf(buf, sizeof buf, "%.12g,%.12g,%.9g,,,,,,0,0\n", w.x, w.y, w.yaw);
    } else {
      std::snprintf(buf, sizeof buf, "%.12g,%.12g,%.9g,%.10g,%.7g,%.7g,%.7g,%.7g,%d,1\n", w.x, w.y,
                    w.yaw, frame.world_z(s.z), s.a, s.b, s.c, s.sigma,
                    map.traversable(p.x, p.y, p.yaw) ? 1 : 0);
    }
    out << buf;
  }
  out.flush();
  if (!out) throw RunError(path + ": write failed (disk full?)");
  if (off > 0)
    log::warn(std::to_string(off) + " of " + std::to_string(poses.size()) +
              " query poses are outside the map: their value fields are empty and in_map is 0");
}

}  // namespace

int run_map(const CommonOptions& common, const MapOptions& o) {
  if (o.terrain.empty())
    throw InputError(
        "uneven map: --terrain FILE is required (a .pcd/.ply cloud or a scenario .yaml)");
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
  const mapping::TerrainMap& map = world.map();
  for (const auto& line : world.describe()) std::printf("%s\n", line.c_str());
  for (const auto& w : world.warnings()) log::warn(w);
  if (o.prebuild_tiles) {
    if (!map.tiles())
      throw InputError("uneven map --prebuild-tiles: the map fits mapping.memory_mb (" +
                       format_double(cfg.mapping.memory_mb) +
                       " MB) and was built whole; tiles are for larger maps");
    const auto t0 = std::chrono::steady_clock::now();
    map.tiles()->prebuild(wo.jobs, true);
    const mapping::TileStats st = map.tiles()->stats();
    std::printf(
        "tiles        %d x %d x %d in %.1f s: %lld cells fitted, %lld tiles read back, "
        "%lld damaged records skipped, %lld tiles saved -> %s\n",
        map.tiles()->tiles_x(), map.tiles()->tiles_y(), map.tiles()->yaw_bands(),
        elapsed_ms(t0) / 1000.0, static_cast<long long>(st.cells_computed),
        static_cast<long long>(st.tiles_loaded), static_cast<long long>(st.records_rejected),
        static_cast<long long>(st.tiles_written), map.tiles()->options().folder.c_str());
  }
  if (!o.query.empty()) {
    const auto poses = read_query_poses(o.query);
    write_query_values(world, poses, o.out);
    std::printf("query        %zu poses -> %s\n", poses.size(), o.out.c_str());
  }
  if (!o.export_ply.empty()) {
    mapping::export_ply(map, world.frame(), o.yaw, o.export_ply);
    std::printf("export       yaw %g rad -> %s\n", o.yaw, o.export_ply.c_str());
  }
  return 0;
}

int run_scene_generate(const CommonOptions&, const SceneOptions& o) {
  if (o.out.empty()) throw InputError("uneven scene generate: --out FILE.pcd|FILE.ply is required");
  terrain::SceneOptions so;
  so.kind = terrain::parse_scene_kind(o.kind);
  so.seed = o.seed;
  so.size_m = o.size_m;
  so.density = o.density;
  so.tilt_rad = o.tilt_rad;
  if (!std::isfinite(o.rotate_rad)) throw InputError("--rotate: expected a finite angle [rad]");
  const terrain::Cloud cloud = terrain::generate_scene(so);
  if (o.origin.empty() && o.rotate_rad == 0.0) {
    terrain::save_cloud(cloud, o.out, o.ascii);
  } else {
    // A georeferenced copy for tests and examples: rotated about the scene's centre, then
    // shifted, computed and written in double precision.
    const std::array<double, 3> shift =
        o.origin.empty() ? std::array<double, 3>{}
                         : parse_triple(o.origin, "--origin", "X,Y,Z (three numbers, metres)");
    const double c = std::cos(o.rotate_rad), s = std::sin(o.rotate_rad);
    terrain::WorldCloud world;
    world.points.reserve(cloud.points.size());
    for (const Point3& p : cloud.points)
      world.points.push_back(
          {shift[0] + c * p.x - s * p.y, shift[1] + s * p.x + c * p.y, shift[2] + p.z});
    terrain::save_cloud(world, o.out, o.ascii);
  }
  std::printf("scene        %s, seed %llu, %.2f x %.2f m, %zu points -> %s\n", o.kind.c_str(),
              o.seed, o.size_m, o.size_m, cloud.points.size(), o.out.c_str());
  return 0;
}

namespace {

std::string outside_map(double x, double y, const pipeline::World& world) {
  return world.outside_map(x, y);
}

void make_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError(dir + ": cannot create the output folder: " + ec.message());
}

void write_metrics(const std::string& path, const metrics::PairRecord& r) {
  std::string header;
  for (const auto& c : metrics::record_columns()) header += (header.empty() ? "" : ",") + c;
  write_text_file(path, header + "\n" + metrics::to_csv_row(r));
}

void print_tracking(const tracking::TrackingResult& tr) {
  std::printf(
      "tracking     %s: error mean %.4f m, rmse %.4f m, max %.4f m, cross-track %.4f m, final %.4f "
      "m / %.3f rad\n",
      status_name(tr.status), tr.error_mean_m, tr.error_rmse_m, tr.error_max_m,
      tr.cross_track_mean_m, tr.final_position_error_m, tr.final_yaw_error_rad);
  std::printf(
      "simulated    %.2f s in %.3f s wall (%.0fx real time), MPC %.3f ms mean / %.3f ms max per "
      "period, constrained %ld, fallbacks %ld\n",
      tr.simulated_s, tr.wall_s, tr.wall_s > 0 ? tr.simulated_s / tr.wall_s : 0.0, tr.mpc_ms_mean,
      tr.mpc_ms_max, tr.mpc_constrained, tr.mpc_failures);
  if (tr.plant == config::PlantKind::kBullet) {
    const double wheel_steps = 4.0 * std::max(1L, tr.physics_steps);
    std::printf(
        "plant        bullet: %ld physics steps, wheels airborne %.2f %%, sliding %.2f %%\n",
        tr.physics_steps, 100.0 * tr.wheel_steps_airborne / wheel_steps,
        100.0 * tr.wheel_steps_sliding / wheel_steps);
  }
  if (tr.unknown_contacts > 0)
    log::warn(std::to_string(tr.unknown_contacts) +
              " contact evaluations found too few points (flat ground assumed)");
}

}  // namespace

int run_plan(const CommonOptions& common, const PlanOptions& o) {
  const bool explicit_pose = !o.start.empty() || !o.goal.empty();
  if (explicit_pose && (o.start.empty() || o.goal.empty()))
    throw InputError("uneven plan: --start and --goal go together");
  if (explicit_pose && o.pair >= 0)
    throw InputError("uneven plan: give --pair or --start/--goal, not both");
  const config::Scenario sc = config::load_scenario(o.scenario, common.config_file, common.sets);
  PosePair pair;
  if (explicit_pose) {
    pair.start = parse_pose(o.start, "--start");
    pair.goal = parse_pose(o.goal, "--goal");
    if (std::hypot(pair.goal.x - pair.start.x, pair.goal.y - pair.start.y) < 1e-9 &&
        std::abs(wrap_angle(pair.goal.yaw - pair.start.yaw)) < 1e-9)
      throw InputError("uneven plan: --start equals --goal");
  }
  pipeline::WorldOptions wo;
  wo.jobs = sc.config.bench.jobs;
  const pipeline::World world(sc.terrain, sc.config, wo);
  const mapping::TerrainMap& map = world.map();
  if (explicit_pose) {
    for (const auto& [name, p] :
         {std::pair<const char*, Pose2>{"--start", pair.start}, {"--goal", pair.goal}})
      if (!world.frame().contains_world(p.x, p.y))
        throw InputError(std::string("uneven plan: ") + name + " " + outside_map(p.x, p.y, world));
  } else {
    if (sc.pairs.kind == config::PairSource::Kind::kNone)
      throw InputError(sc.path + ": the scenario has no pairs; give --start and --goal");
    const std::vector<PosePair> pairs = pipeline::scenario_pairs(sc, world);
    const int want = o.pair >= 0 ? o.pair : 0;
    const auto it = std::find_if(pairs.begin(), pairs.end(),
                                 [want](const PosePair& p) { return p.id == want; });
    if (it == pairs.end())
      throw InputError("uneven plan: --pair " + std::to_string(want) +
                       ": the scenario has pairs 0.." + std::to_string(pairs.back().id));
    pair = *it;
  }
  const auto fe = frontend::make_front_end(sc.config, map);
  pipeline::PairOptions po;
  po.deadline_s = sc.config.bench.pair_timeout_s;
  po.keep_outputs = true;
  const pipeline::PairOutcome outputs = pipeline::evaluate_pair(world, sc.config, *fe, pair, po);
  const metrics::PairRecord& r = outputs.record;

  const std::string dir =
      o.out.empty() ? "results/runs/" + sc.name + "-plan-" + utc_now("%Y%m%d-%H%M%S") : o.out;
  make_folder(dir);
  write_text_file(dir + "/config.yaml", config::to_yaml(sc.config));
  const TerrainFrame& frame = world.frame();
  if (!outputs.path.empty())
    write_text_file(dir + "/path.csv", metrics::path_csv(outputs.path, frame));
  if (outputs.trajectory)
    write_text_file(dir + "/trajectory.csv", metrics::trajectory_csv(outputs.dense, frame));
  if (r.tracked)
    write_text_file(dir + "/tracking.csv", metrics::tracking_csv(outputs.tracking, frame));
  write_metrics(dir + "/metrics.csv", r);

  const auto& p = r.pair;
  std::printf("pair         %d: (%.3f, %.3f, %.3f) -> (%.3f, %.3f, %.3f)\n", p.id, p.start.x,
              p.start.y, p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw);
  std::printf("status       %s: %s\n", status_name(r.status), r.message.c_str());
  std::printf("time         front end %.1f ms, back end %.1f ms, total %.1f ms\n", r.front_end_ms,
              r.back_end_ms, r.plan_ms);
  if (!r.solver_result.empty()) {
    std::string trace;
    for (const auto& it : outputs.solver_trace) {
      char step[48];
      std::snprintf(step, sizeof step, "%s%.2g", trace.empty() ? "" : " ", it.residual);
      trace += step;
    }
    std::printf("solver       %s: %d outer iteration%s, %d evaluations, NLopt %s%s%s\n",
                sc.config.backend.driver == config::BackendDriver::kPhr ? "PHR" : "AUGLAG",
                r.outer_iterations, r.outer_iterations == 1 ? "" : "s", r.solver_evaluations,
                r.solver_result.c_str(), trace.empty() ? "" : "; residual per outer iteration ",
                trace.c_str());
    if (r.has_trajectory)
      std::printf(
          "cost         %.4g at the initial guess, %.4g returned (weighted jerk + roughness "
          "+ time)\n",
          r.cost_initial, r.cost_final);
  }
  if (!outputs.path.empty()) {
    const auto stretches = split_at_cusps(outputs.path);
    const long reverse = std::count_if(stretches.begin(), stretches.end(),
                                       [](const PathSegment& s) { return s.direction < 0; });
    std::printf("path         %.2f m, %zu stretch%s (%ld reversing, %zu cusp%s)\n",
                path_length(outputs.path), stretches.size(), stretches.size() == 1 ? "" : "es",
                reverse, stretches.size() - 1, stretches.size() == 2 ? "" : "s");
  }
  if (r.has_trajectory)
    std::printf(
        "trajectory   %.2f m in %.2f s, max v_x %.3f m/s, mean |kappa| %.3f 1/m, worst violation "
        "%.4f\n",
        r.length_m, r.duration_s, r.max_vx, r.kappa_mean, r.max_rel_violation);
  if (r.tracked) print_tracking(outputs.tracking);
  std::printf("written      %s/{metrics.csv,trajectory.csv,tracking.csv,path.csv,config.yaml}\n",
              dir.c_str());
  return r.status == PlanStatus::kOk ? 0 : 1;
}

int run_track(const CommonOptions& common, const TrackOptions& o) {
  const config::Scenario sc = config::load_scenario(o.scenario, common.config_file, common.sets);
  const std::vector<TimedPose> poses = tracking::read_trajectory_csv(o.trajectory);
  pipeline::WorldOptions wo;
  wo.jobs = sc.config.bench.jobs;
  const pipeline::World world(sc.terrain, sc.config, wo);
  const pipeline::TrajectoryOutcome out =
      pipeline::evaluate_trajectory(world, sc.config, poses, o.trajectory);
  const metrics::PairRecord& r = out.record;
  const backend::Assessment& a = out.assessment;
  const tracking::TrackingResult& tr = out.tracking;

  const std::string dir =
      o.out.empty() ? "results/runs/" + sc.name + "-track-" + utc_now("%Y%m%d-%H%M%S") : o.out;
  make_folder(dir);
  write_text_file(dir + "/config.yaml", config::to_yaml(sc.config));
  write_text_file(dir + "/tracking.csv", metrics::tracking_csv(tr, world.frame()));
  write_metrics(dir + "/metrics.csv", r);
  std::printf(
      "trajectory   %s: %zu samples, %.2f m in %.2f s, max v_x %.3f m/s, mean |kappa| %.3f 1/m\n",
      o.trajectory.c_str(), poses.size(), a.length_m, a.duration_s, a.max_vx, a.kappa_mean);
  std::printf("limits       worst relative violation %.4f (%s)\n", a.max_rel_violation(),
              a.violated().c_str());
  print_tracking(tr);
  std::printf("written      %s/{metrics.csv,tracking.csv,config.yaml}\n", dir.c_str());
  return tr.status == PlanStatus::kOk ? 0 : 1;
}

namespace {

std::string cache_dir_of(const CommonOptions& common, const CacheOptions& o) {
  if (!o.dir.empty()) return o.dir;
  return mapping::cache_folder(
      config::load_config(common.config_file, common.sets).mapping.cache_dir);
}

std::string megabytes(std::uintmax_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

int run_cache_list(const CommonOptions& common, const CacheOptions& o) {
  const std::string dir = cache_dir_of(common, o);
  const auto caches = mapping::list_caches(dir);
  std::uintmax_t total = 0;
  for (const auto& c : caches) {
    total += c.bytes;
    std::printf("%10s  %6.1f days  %s  %s\n", megabytes(c.bytes).c_str(), c.age_days,
                std::filesystem::path(c.path).filename().string().c_str(), c.summary.c_str());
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
  const auto removed = mapping::clean_caches(dir, o.older_than_days, o.all);
  for (const auto& c : removed) total += c.bytes;
  std::printf("cache        %s: removed %zu files, %s\n", dir.c_str(), removed.size(),
              megabytes(total).c_str());
  return 0;
}

}  // namespace uneven::cli
