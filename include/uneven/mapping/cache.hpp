#pragma once
/// The binary mapping cache: versioned, identified by its inputs, checksummed, written atomically.
///
/// Layout (little-endian): "UNEVMAP\0", u32 format version, u32 header length, header text
/// ("key=value" lines naming every input), u64 XXH3 of the header, zero padding to a 64-byte
/// boundary, the cells (16 bytes each, yaw fastest), one flag byte per cell, u64 XXH3 of cells
/// and flags. A valid cache is memory-mapped and used in place.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/mapping/pose_map.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::mapping {

constexpr std::uint32_t kCacheFormatVersion = 1;

/// Everything a cache's values depend on, as named text fields.
struct CacheIdentity {
  std::vector<std::pair<std::string, std::string>> fields;
  std::uint64_t hash() const;
  std::string text() const;
};

/// Identity of the map built from `points` (preprocessed, local frame) with the mapping options
/// `m` in the resolved `frame` (origin, map area and crop box, whether given or inferred).
/// unknown_policy is applied at query time and is not part of it.
CacheIdentity make_identity(const std::vector<Point3>& points, const config::MappingConfig& m,
                            const TerrainFrame& frame);

enum class CacheStatus { kValid, kMissing, kStale, kCorrupt, kVersion };

struct CacheRead {
  CacheStatus status = CacheStatus::kMissing;
  std::string message;  ///< why it is not valid (names the file and what differs)
  PoseMap map;
};

/// Reads and validates a cache against the expected identity. Never throws for a bad cache:
/// the status says what is wrong.
CacheRead read_cache(const std::string& path, const CacheIdentity& expected);

/// Writes to a temporary file in the same folder, then renames it into place, so readers and
/// concurrent writers never see a half-written cache. Throws RunError on I/O failure.
void write_cache(const std::string& path, const PoseMap& map, const CacheIdentity& identity);

/// The frame of a map built without a cloud (tests, tools): the explicit mapping.bounds, the
/// explicit origin or 0, the explicit crop box or none.
TerrainFrame frame_of(const config::MappingConfig& m);

/// The caches' folder: `configured` (mapping.cache_dir) when set, else
/// `${XDG_CACHE_HOME:-$HOME/.cache}/uneven`.
std::string cache_folder(const std::string& configured = "");

/// `<cache_folder(configured)>/<identity hash>.map`.
std::string default_cache_path(const CacheIdentity& identity, const std::string& configured = "");

/// One cache file of a folder, for `uneven cache list|clean`.
struct CacheEntry {
  std::string path;
  std::uintmax_t bytes = 0;
  double age_days = 0.0;  ///< since it was last written or used
  std::string summary;    ///< what it maps (grid, cloud points), or why it is not readable
};
/// The *.map files of `folder`, least recently used first.
std::vector<CacheEntry> list_caches(const std::string& folder);
/// Removes the caches unused for more than `older_than_days` (all with `all`), and temporary
/// files of writes that died more than an hour ago. Returns what it removed.
std::vector<CacheEntry> clean_caches(const std::string& folder, double older_than_days, bool all);
/// Removes least recently used caches other than `keep` until the folder holds at most
/// `max_bytes`. Returns what it removed.
std::vector<CacheEntry> enforce_cache_cap(const std::string& folder, std::uintmax_t max_bytes,
                                          const std::string& keep);

struct ObtainOptions {
  std::string cache_path;   ///< empty: default_cache_path
  bool rebuild = false;     ///< build even when a valid cache exists
  bool no_rebuild = false;  ///< an absent, stale or corrupt cache is an InputError
  int jobs = 0;             ///< construction threads, 0 = all cores
  bool progress = true;
};

struct ObtainReport {
  bool built = false;
  std::string cache_path;
  std::string identity;  ///< hex identity hash
  std::string terrain_format;
  std::string terrain_crs;       ///< rasters: the CRS and its unit, as terrain::LoadReport::crs
  double terrain_pixel_m = 0.0;  ///< rasters: the pixel edge [m]; clouds 0
  std::size_t points_in_file = 0, points_used = 0, dropped_nonfinite = 0;
  std::size_t points_cropped = 0;  ///< inside the crop box, before the voxel grid
  TerrainFrame frame;              ///< origin, map area and crop box in force
  Extent3 cloud_extent;            ///< the cloud as read, its own frame
  Extent3 cropped_extent;          ///< inside the crop box, its own frame
  double cloud_seconds = 0.0;      ///< load, preprocess and hash
  double load_seconds = 0.0;       ///< cache validation and load (when loaded)
  double build_seconds = 0.0;
  double write_seconds = 0.0;
  int threads = 1;
  bool cache_written = false;  ///< false when the cache location was not writable (warned)
  bool tiled = false;  ///< beyond mapping.memory_mb: tiles on demand, cache_path their folder
  int tile_cells = 0, tile_yaws = 0;
  std::size_t tiles_on_disk = 0;  ///< chunk files (saved tiles) in the folder
};

/// A whole map (its grid within mapping.memory_mb), or what a tiled one is computed from.
struct ObtainedMap {
  PoseMap whole;                     ///< unless `tiled`
  std::optional<TiledSource> tiled;  ///< the cloud and grid; tiles are computed by the map
};

/// Loads the terrain; a grid within mapping.memory_mb is then loaded from its cache or built (and
/// written) as below, a larger one is returned as a tiled source whose tiles go to the folder
/// `<cache folder>/<identity>-<tile_cells>x<tile_yaws>.tiles` (or options.cache_path). `rebuild`
/// removes that folder first; `no_rebuild` requires it to hold tiles.
ObtainedMap obtain_terrain(const std::string& terrain_path, const config::MappingConfig& mapping,
                           const ObtainOptions& options, ObtainReport* report = nullptr,
                           std::vector<Point3>* points = nullptr);

/// Loads the terrain, then loads the matching cache or builds (and writes) the map. A stale or
/// corrupt cache is rebuilt with a warning naming what differs; with `no_rebuild` it throws
/// InputError instead. `points`, when given, receives the preprocessed cloud in the local frame
/// (the simulator's ground truth). A map beyond mapping.memory_mb is an InputError here.
PoseMap obtain_map(const std::string& terrain_path, const config::MappingConfig& mapping,
                   const ObtainOptions& options, ObtainReport* report = nullptr,
                   std::vector<Point3>* points = nullptr);

}  // namespace uneven::mapping
