// Obtaining a terrain's map (mapping/cache.hpp): the cloud loaded and preprocessed, then a whole
// map read from its cache or built and cached, or the source of a tiled one.
#include <chrono>
#include <filesystem>

#include "uneven/core/error.hpp"
#include "uneven/core/hash.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/builder.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/terrain/cloud.hpp"

namespace fs = std::filesystem;

namespace uneven::mapping {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ObtainedMap obtain_terrain(const std::string& terrain_path, const config::MappingConfig& mapping,
                           const ObtainOptions& options, ObtainReport* report,
                           std::vector<Point3>* points) {
  ObtainReport rep;
  auto t0 = std::chrono::steady_clock::now();
  terrain::LoadReport load;
  terrain::PreparedCloud prepared;
  terrain::PreprocessReport pre;
  {
    terrain::LoadOptions lo;
    lo.las_classes = mapping.las_classes;
    const terrain::WorldCloud raw = terrain::load_cloud(terrain_path, &load, lo);
    prepared = terrain::preprocess(raw, mapping, terrain_path, &pre);
  }  // the double-precision copy is released before the build
  const terrain::Cloud& cloud = prepared.cloud;
  const TerrainFrame& frame = prepared.frame;
  const CacheIdentity identity = make_identity(cloud.points, mapping, frame);
  rep.frame = frame;
  rep.cloud_extent = pre.input_extent;
  rep.cropped_extent = pre.cropped_extent;
  rep.points_cropped = pre.after_crop;
  rep.cloud_seconds = seconds_since(t0);
  rep.terrain_format = load.format;
  rep.terrain_crs = load.crs;
  rep.terrain_pixel_m = load.pixel_m;
  rep.points_in_file = load.points_in_file;
  rep.dropped_nonfinite = load.dropped_nonfinite;
  rep.points_used = cloud.points.size();
  rep.identity = hex64(identity.hash());
  const GridSpec spec = GridSpec::from_config(mapping, frame.local_bounds());
  ObtainedMap out;

  // A grid larger than mapping.memory_mb is computed in tiles as the queries need them.
  const double whole_mb =
      static_cast<double>(spec.cell_count()) * (sizeof(CellValue) + 2) / (1024.0 * 1024.0);
  if (whole_mb > mapping.memory_mb) {
    rep.tiled = true;
    rep.tile_cells = mapping.tile_cells;
    rep.tile_yaws = mapping.tile_yaws;
    rep.cache_path = options.cache_path.empty()
                         ? cache_folder(mapping.cache_dir) + "/" + rep.identity + "-" +
                               std::to_string(mapping.tile_cells) + "x" +
                               std::to_string(mapping.tile_yaws) + ".tiles"
                         : options.cache_path;
    std::error_code ec;
    if (options.rebuild) fs::remove_all(rep.cache_path, ec);
    for (const auto& e : fs::directory_iterator(rep.cache_path, ec))
      rep.tiles_on_disk += e.path().extension() == ".chunk";
    if (options.no_rebuild && rep.tiles_on_disk == 0)
      throw InputError(rep.cache_path + ": no tile files of this map (--no-rebuild given)");
    // Its time is its last use, as for a whole-map cache.
    fs::last_write_time(rep.cache_path, fs::file_time_type::clock::now(), ec);
    TiledSource src;
    src.points = cloud.points;
    src.spec = spec;
    src.mapping = mapping;
    src.options.tile_cells = mapping.tile_cells;
    src.options.tile_yaws = mapping.tile_yaws;
    src.options.memory_bytes = static_cast<std::size_t>(mapping.memory_mb * 1024.0 * 1024.0);
    src.options.folder = rep.cache_path;
    src.options.identity = identity.hash();
    out.tiled = std::move(src);
    if (report) *report = rep;
    if (points) *points = cloud.points;
    return out;
  }

  rep.cache_path = options.cache_path.empty() ? default_cache_path(identity, mapping.cache_dir)
                                              : options.cache_path;
  PoseMap& map = out.whole;
  bool need_build = true;
  if (!options.rebuild) {
    t0 = std::chrono::steady_clock::now();
    CacheRead cr = read_cache(rep.cache_path, identity);
    rep.load_seconds = seconds_since(t0);
    if (cr.status == CacheStatus::kValid) {
      map = std::move(cr.map);
      need_build = false;
      // Its time is its last use: `uneven cache clean` and the size cap remove the unused first.
      std::error_code ec;
      fs::last_write_time(rep.cache_path, fs::file_time_type::clock::now(), ec);
    } else if (options.no_rebuild) {
      throw InputError(cr.message + " (--no-rebuild given)");
    } else if (cr.status != CacheStatus::kMissing) {
      log::warn(cr.message + "; rebuilding");
    }
  }
  if (need_build) {
    BuildStats stats;
    map = build_pose_map(cloud.points, spec, mapping, options.jobs, options.progress, &stats);
    rep.build_seconds = stats.seconds;
    rep.threads = stats.threads;
    rep.built = true;
    t0 = std::chrono::steady_clock::now();
    try {
      write_cache(rep.cache_path, map, identity);
      rep.cache_written = true;
    } catch (const RunError& e) {
      // A read-only or full cache location costs the next run a rebuild, not this run's results.
      log::warn(std::string(e.what()) +
                "; continuing without caching (set mapping.cache_dir or --cache to a writable "
                "place to keep the map)");
    }
    rep.write_seconds = seconds_since(t0);
    if (rep.cache_written && mapping.cache_max_mb > 0.0 && options.cache_path.empty()) {
      const auto cap = static_cast<std::uintmax_t>(mapping.cache_max_mb * 1024.0 * 1024.0);
      for (const CacheEntry& gone :
           enforce_cache_cap(cache_folder(mapping.cache_dir), cap, rep.cache_path))
        log::info("cache        removed " + gone.path + " (least recently used; " +
                  "mapping.cache_max_mb " + format_double(mapping.cache_max_mb) + ")");
    }
  }
  if (report) *report = rep;
  if (points) *points = cloud.points;
  return out;
}

PoseMap obtain_map(const std::string& terrain_path, const config::MappingConfig& mapping,
                   const ObtainOptions& options, ObtainReport* report,
                   std::vector<Point3>* points) {
  ObtainedMap m = obtain_terrain(terrain_path, mapping, options, report, points);
  if (m.tiled)
    throw InputError(terrain_path + ": the map exceeds mapping.memory_mb (" +
                     format_double(mapping.memory_mb) +
                     " MB) and is tiled; this tool needs the whole grid in memory (raise "
                     "mapping.memory_mb)");
  return std::move(m.whole);
}

}  // namespace uneven::mapping
