#pragma once
/// The library side of the commands around planning: map queries, export and tile prebuilding
/// (`uneven map`), the cache folder (`uneven cache`) and generated scenes (`uneven scene`). The
/// CLI parses their arguments and prints what these return.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/pipeline/world.hpp"

namespace uneven::pipeline {

/// Reads `x,y,yaw` rows (cloud frame; header required, any column order, extra columns ignored)
/// from `poses_csv` and writes the map's values at them to `values_csv`: x,y,yaw,z,zb_x,zb_y,
/// zb_z,sigma,traversable,in_map, positions and heights in the cloud's frame, value fields empty
/// for poses off the map (with a warning). Returns the number of poses.
std::size_t write_map_queries(const World& world, const std::string& poses_csv,
                              const std::string& values_csv);

/// The map at one yaw as a coloured PLY (traversable / blocked / unknown), cloud frame.
void export_map_ply(const World& world, double yaw, const std::string& path);

/// Computes and saves every tile of a tiled map with `jobs` threads; returns the summary line.
/// Throws InputError when the map was built whole (it fits mapping.memory_mb).
std::string prebuild_tiles(const World& world, const config::MappingConfig& mapping, int jobs);

/// The cache folder of `uneven cache`: `dir` when given, else mapping.cache_dir's, else the
/// default (CONTRACT.md section 4).
std::string cache_folder_of(const std::string& dir, const config::MappingConfig& mapping);
using mapping::CacheEntry;
using mapping::clean_caches;
using mapping::list_caches;

/// A generated test terrain (`uneven scene generate`), optionally in a georeferenced frame.
struct GeneratedScene {
  std::string kind = "hills";  ///< a terrain::SceneKind name
  std::uint64_t seed = 1;
  double size_m = 10.5, density = 400.0, tilt_rad = 0.0;
  std::array<double, 3> origin{};  ///< shift into the georeferenced frame [m]
  double rotate_rad = 0.0;         ///< rotation about the scene's centre, before the shift
  std::string path;                ///< .pcd, .ply, .las or .tif/.tiff (a GeoTIFF of the surface)
  bool ascii = false;
  int epsg = 0;  ///< GeoTIFF: its CRS (0 = none)
};
/// Generates and writes the scene (doubles when shifted or rotated); returns its point count.
/// Throws InputError for an unknown kind or a bad size, density or angle.
std::size_t write_generated_scene(const GeneratedScene& scene);

/// A field-sized terrain from a small one (`uneven scene tile`): nx x ny copies of the cloud's
/// xy extent side by side, every other copy mirrored in x and in y so that neighbours meet
/// along their shared edge (no steps), then rotated about the whole's centre and shifted.
struct TiledScene {
  std::string terrain;  ///< the cloud tiled (any format load_cloud reads)
  int nx = 2, ny = 2;
  double rotate_rad = 0.0;         ///< about the tiled whole's centre, before the shift
  std::array<double, 3> origin{};  ///< added to every point (the whole's centre at x, y) [m]
  std::string path;                ///< .pcd, .ply or .las, written in double precision
  bool ascii = false;
};
/// Writes the tiled scene; returns its point count. Throws InputError for a bad count or angle,
/// or a terrain that cannot be read (naming it).
std::size_t write_tiled_scene(const TiledScene& scene);

}  // namespace uneven::pipeline
