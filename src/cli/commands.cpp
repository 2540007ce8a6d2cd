#include "commands.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::cli {
namespace {

/// Reads `x,y,yaw` rows (header required, any column order, extra columns ignored).
std::vector<Pose2> read_query_poses(const std::string& path) {
  const auto lines = split(read_file(path), '\n');
  std::size_t li = 0;
  while (li < lines.size() && trim(lines[li]).empty()) ++li;
  if (li == lines.size()) throw InputError(path + ": empty file (expected a header x,y,yaw)");
  std::map<std::string, std::size_t> col;
  const auto header = split(trim(lines[li]), ',');
  for (std::size_t i = 0; i < header.size(); ++i) col[trim(header[i])] = i;
  for (const char* c : {"x", "y", "yaw"})
    if (!col.count(c))
      throw InputError(path + ":" + std::to_string(li + 1) + ": missing column '" + c +
                       "' (expected header x,y,yaw)");
  std::vector<Pose2> poses;
  for (std::size_t i = li + 1; i < lines.size(); ++i) {
    const std::string line = trim(lines[i]);
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != header.size())
      throw InputError(path + ":" + std::to_string(i + 1) + ": expected " +
                       std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
    double v[3];
    const char* names[3] = {"x", "y", "yaw"};
    for (int k = 0; k < 3; ++k) {
      const auto d = parse_double(cells[col.at(names[k])]);
      if (!d || !std::isfinite(*d))
        throw InputError(path + ":" + std::to_string(i + 1) + ": column '" + names[k] +
                         "': expected a finite number, got '" + trim(cells[col.at(names[k])]) + "'");
      v[k] = *d;
    }
    poses.push_back({v[0], v[1], v[2]});
  }
  return poses;
}

void write_query_values(const mapping::TerrainMap& map, const std::vector<Pose2>& poses,
                        const std::string& path) {
  std::ofstream out(path);
  if (!out) throw RunError(path + ": cannot create output file");
  out << "x,y,yaw,z,zb_x,zb_y,zb_z,sigma,traversable,in_map\n";
  int off = 0;
  char buf[512];
  for (const auto& p : poses) {
    mapping::TerrainSample s;
    if (!map.sample(p.x, p.y, p.yaw, s)) {
      ++off;
      std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,,,,,,0,0\n", p.x, p.y, p.yaw);
    } else {
      std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.7g,%.7g,%.7g,%.7g,%.7g,%d,1\n", p.x, p.y,
                    p.yaw, s.z, s.a, s.b, s.c, s.sigma, map.traversable(p.x, p.y, p.yaw) ? 1 : 0);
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
  if (o.terrain.empty()) throw InputError("uneven map: --terrain FILE is required (a .pcd/.ply cloud or a scenario .yaml)");
  if (o.rebuild && o.no_rebuild) throw InputError("uneven map: --rebuild and --no-rebuild exclude each other");
  if (!o.query.empty() && o.out.empty()) throw InputError("uneven map: --query needs --out VALUES.csv");
  if (o.query.empty() && !o.out.empty()) throw InputError("uneven map: --out needs --query POSES.csv");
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
  mapping::ObtainOptions opt;
  opt.cache_path = o.cache;
  opt.rebuild = o.rebuild;
  opt.no_rebuild = o.no_rebuild;
  opt.jobs = o.jobs >= 0 ? o.jobs : cfg.bench.jobs;
  mapping::ObtainReport rep;
  mapping::PoseMap pm = mapping::obtain_map(terrain, cfg, opt, &rep);
  const mapping::TerrainMap map(std::move(pm), cfg.limits, cfg.mapping.unknown_policy);
  const auto& g = map.spec();
  const auto fr = map.fractions();
  std::printf("terrain      %s (%s, %zu points, %zu used after preprocessing)\n", terrain.c_str(),
              rep.terrain_format.c_str(), rep.points_in_file, rep.points_used);
  std::printf("grid         %d x %d x %d = %lld cells, x [%g, %g] y [%g, %g] m, %g m, yaw %s %.4f rad\n",
              g.nx, g.ny, g.nyaw, static_cast<long long>(g.cell_count()), g.x_min, g.x_max(),
              g.y_min, g.y_max(), g.xy_resolution, g.yaw_periodic ? "ring" : "reference layout",
              g.yaw_resolution);
  if (rep.built)
    std::printf("built        %.3f s on %d threads, cache written in %.3f s\n", rep.build_seconds,
                rep.threads, rep.write_seconds);
  else
    std::printf("loaded       cache validated and loaded in %.3f s\n", rep.load_seconds);
  std::printf("cloud        loaded, preprocessed and hashed in %.3f s\n", rep.cloud_seconds);
  std::printf("cells        free %.1f%%, occupied %.1f%%, unknown ground %.1f%%; xy cells free at every yaw %.1f%%\n",
              100 * fr.free, 100 * fr.occupied, 100 * fr.unknown, 100 * fr.free_columns);
  std::printf("cache        %s (identity %s)\n", rep.cache_path.c_str(), rep.identity.c_str());
  if (!o.query.empty()) {
    const auto poses = read_query_poses(o.query);
    write_query_values(map, poses, o.out);
    std::printf("query        %zu poses -> %s\n", poses.size(), o.out.c_str());
  }
  if (!o.export_ply.empty()) {
    mapping::export_ply(map, o.yaw, o.export_ply);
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
  const terrain::Cloud cloud = terrain::generate_scene(so);
  terrain::save_cloud(cloud, o.out, o.ascii);
  std::printf("scene        %s, seed %llu, %.2f x %.2f m, %zu points -> %s\n", o.kind.c_str(),
              o.seed, o.size_m, o.size_m, cloud.points.size(), o.out.c_str());
  return 0;
}

int run_not_built(const std::string& command, const std::string& issue) {
  log::error("uneven " + command + ": not built yet (tracked in issue " + issue + ")");
  return 2;
}

}  // namespace uneven::cli
