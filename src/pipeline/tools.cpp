#include "uneven/pipeline/tools.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "uneven/core/clock.hpp"
#include "uneven/core/csv.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/terrain/cloud.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::pipeline {

std::size_t write_map_queries(const World& world, const std::string& poses_csv,
                              const std::string& values_csv) {
  std::vector<Pose2> poses;
  for (const auto& v : parse_numeric_csv(read_file(poses_csv), poses_csv, {"x", "y", "yaw"}).values)
    poses.push_back({v[0], v[1], v[2]});
  const mapping::TerrainMap& map = world.map();
  const TerrainFrame& frame = world.frame();
  std::ofstream out(values_csv);
  if (!out) throw RunError(values_csv + ": cannot create output file");
  out << "x,y,yaw,z,zb_x,zb_y,zb_z,sigma,traversable,in_map\n";
  std::size_t off = 0;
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
  if (!out) throw RunError(values_csv + ": write failed (disk full?)");
  if (off > 0)
    log::warn(std::to_string(off) + " of " + std::to_string(poses.size()) +
              " query poses are outside the map: their value fields are empty and in_map is 0");
  return poses.size();
}

void export_map_ply(const World& world, double yaw, const std::string& path) {
  mapping::export_ply(world.map(), world.frame(), yaw, path);
}

std::string prebuild_tiles(const World& world, const config::MappingConfig& mapping, int jobs) {
  const mapping::TileStore* tiles = world.map().tiles();
  if (!tiles)
    throw InputError("uneven map --prebuild-tiles: the map fits mapping.memory_mb (" +
                     format_double(mapping.memory_mb) +
                     " MB) and was built whole; tiles are for larger maps");
  const auto t0 = std::chrono::steady_clock::now();
  tiles->prebuild(jobs, true);
  const mapping::TileStats st = tiles->stats();
  return printf_text(
      "tiles        %d x %d x %d in %.1f s: %lld cells fitted, %lld tiles read back, "
      "%lld damaged records skipped, %lld killed runs' partial records cut, %lld tiles "
      "saved -> %s",
      tiles->tiles_x(), tiles->tiles_y(), tiles->yaw_bands(), elapsed_ms(t0) / 1000.0,
      static_cast<long long>(st.cells_computed), static_cast<long long>(st.tiles_loaded),
      static_cast<long long>(st.records_rejected), static_cast<long long>(st.torn_tails_cut),
      static_cast<long long>(st.tiles_written), tiles->options().folder.c_str());
}

std::string cache_folder_of(const std::string& dir, const config::MappingConfig& mapping) {
  return dir.empty() ? mapping::cache_folder(mapping.cache_dir) : dir;
}

std::size_t write_generated_scene(const GeneratedScene& g) {
  terrain::SceneOptions so;
  so.kind = terrain::parse_scene_kind(g.kind);
  so.seed = g.seed;
  so.size_m = g.size_m;
  so.density = g.density;
  so.tilt_rad = g.tilt_rad;
  if (!std::isfinite(g.rotate_rad)) throw InputError("--rotate: expected a finite angle [rad]");
  std::string ext = g.path.size() >= 4 ? g.path.substr(g.path.find_last_of('.') + 1) : "";
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == "tif" || ext == "tiff")
    return terrain::write_scene_geotiff(so, g.origin, g.rotate_rad, g.epsg, g.path);
  if (g.epsg != 0) throw InputError("--epsg: only a GeoTIFF output (.tif) carries a CRS");
  const terrain::Cloud cloud = terrain::generate_scene(so);
  if (g.origin == std::array<double, 3>{} && g.rotate_rad == 0.0) {
    terrain::save_cloud(cloud, g.path, g.ascii);
    return cloud.points.size();
  }
  // A georeferenced copy for tests and examples: rotated about the scene's centre, then
  // shifted, computed and written in double precision.
  const double c = std::cos(g.rotate_rad), s = std::sin(g.rotate_rad);
  terrain::WorldCloud world;
  world.points.reserve(cloud.points.size());
  for (const Point3& p : cloud.points)
    world.points.push_back(
        {g.origin[0] + c * p.x - s * p.y, g.origin[1] + s * p.x + c * p.y, g.origin[2] + p.z});
  terrain::save_cloud(world, g.path, g.ascii);
  return cloud.points.size();
}

std::size_t write_tiled_scene(const TiledScene& t) {
  if (t.nx < 1 || t.ny < 1 || static_cast<long long>(t.nx) * t.ny > 10000)
    throw InputError("--tiles: expected NX,NY between 1 and 10000 tiles in all, got " +
                     std::to_string(t.nx) + "," + std::to_string(t.ny));
  if (!std::isfinite(t.rotate_rad)) throw InputError("--rotate: expected a finite angle [rad]");
  const terrain::WorldCloud in = terrain::load_cloud(t.terrain);
  double x0 = in.points.front().x, x1 = x0, y0 = in.points.front().y, y1 = y0;
  for (const auto& p : in.points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const double w = x1 - x0, h = y1 - y0;
  if (!(w > 0.0) || !(h > 0.0))
    throw InputError(t.terrain + ": the cloud has no xy extent to tile");
  // Tile (i, j) holds the cloud at [x0 + i w, x0 + (i + 1) w] x [...], mirrored for odd i (j):
  // the mirror image of an edge is the same edge, so copies join without a step.
  const double cx = 0.5 * t.nx * w, cy = 0.5 * t.ny * h;
  const double c = std::cos(t.rotate_rad), s = std::sin(t.rotate_rad);
  terrain::WorldCloud out;
  out.points.reserve(in.points.size() * static_cast<std::size_t>(t.nx) *
                     static_cast<std::size_t>(t.ny));
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i)
      for (const auto& p : in.points) {
        const double u = (i % 2 ? x1 - p.x : p.x - x0) + i * w - cx;
        const double v = (j % 2 ? y1 - p.y : p.y - y0) + j * h - cy;
        out.points.push_back(
            {t.origin[0] + c * u - s * v, t.origin[1] + s * u + c * v, t.origin[2] + p.z});
      }
  terrain::save_cloud(out, t.path, t.ascii);
  return out.points.size();
}

}  // namespace uneven::pipeline
