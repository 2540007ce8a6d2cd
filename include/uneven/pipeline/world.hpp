#pragma once
/// The terrain a scenario plans on, built once and shared read-only by every pair: the pose map
/// (loaded from its cache or built), its traversability under the configured limits, and the
/// simulator's ground (the preprocessed cloud, independent of the map's grid), all in the local
/// frame, and the frame that maps them to the cloud's own coordinates, in which every pose a user
/// gives or reads is expressed (CONTRACT.md section 12).
#include <memory>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/frame.hpp"
#include "uneven/core/types.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/methods/method.hpp"
#include "uneven/terrain/surfaces.hpp"
#include "uneven/tracking/simulator.hpp"

namespace uneven::pipeline {

struct WorldOptions {
  std::string cache_path;   ///< empty: the default cache location (CONTRACT.md section 4)
  bool rebuild = false;     ///< build even when a valid cache exists
  bool no_rebuild = false;  ///< an absent, stale or corrupt cache is an InputError
  int jobs = 0;             ///< mapping construction threads, 0 = all cores
  bool progress = true;     ///< progress bar while building
};

class World {
 public:
  /// Loads the terrain cloud and obtains its map for `config` (mapping and limits sections).
  /// Throws InputError for bad input (cloud, cache with no_rebuild), RunError for I/O failures.
  World(const std::string& terrain_path, const config::Config& config, const WorldOptions& options);

  const std::string& terrain_path() const { return terrain_path_; }
  const mapping::TerrainMap& map() const { return *map_; }
  const tracking::Ground& ground() const { return *ground_; }
  /// How the map was obtained: cloud statistics, cache path and identity, timings.
  const mapping::ObtainReport& report() const { return report_; }
  /// The local frame: origin and map area in the cloud's coordinates.
  const TerrainFrame& frame() const { return report_.frame; }

  /// A front end on this world's map for `config` (a front end is used by one thread at a time).
  std::unique_ptr<frontend::FrontEnd> make_front_end(const config::Config& config) const;
  /// The method of config.method on this world's map (used by one thread at a time).
  std::unique_ptr<methods::Method> make_method(const config::Config& config) const;

  /// "(x, y) is outside the map [x0, x1] x [y0, y1] (the cloud spans ...)", cloud frame: the
  /// message of every off-map pose error.
  std::string outside_map(double x, double y) const;

  /// What the map holds against what the cloud offers.
  struct Coverage {
    double ground_share = 0.0;        ///< xy cells of the map with ground (a plane fit) [-]
    double density_per_m2 = 0.0;      ///< preprocessed points per m^2 where the cloud has points
    double points_per_fit = 0.0;      ///< expected points in one plane-fit ellipsoid [-]
    double map_share_of_cloud = 0.0;  ///< map area / the cropped cloud's xy extent [-]
  };
  const Coverage& coverage() const { return coverage_; }
  /// Where the cloud holds several surfaces over the same ground (local frame).
  const terrain::SurfaceLayers& surface_layers() const { return layers_; }
  /// The summary `uneven map` prints and `uneven bench` logs: the cloud's extent and density,
  /// the map's extent and cells, coverage, the cache.
  std::vector<std::string> describe() const;
  /// Warnings about the map against the cloud (low coverage, too thin for mapping.min_points,
  /// a map much smaller than the cloud), each naming the key to change. Empty when all is well.
  std::vector<std::string> warnings() const;

 private:
  std::string terrain_path_;
  std::unique_ptr<mapping::TerrainMap> map_;
  std::unique_ptr<tracking::Ground> ground_;
  mapping::ObtainReport report_;
  config::MappingConfig mapping_;
  Coverage coverage_;
  terrain::SurfaceLayers layers_;
  double height_m_ = 0.0;
  mapping::TerrainMap::Fractions fractions_;
};

/// The scenario's pairs on this world, in the cloud's frame: the listed ones (which must lie on
/// the map), or drawn at random from the largest traversable region (CONTRACT.md section 6).
/// Throws InputError naming the pair and the map area when a listed pose is off the map, and when
/// there are no pairs.
std::vector<PosePair> scenario_pairs(const config::Scenario& scenario, const World& world);

}  // namespace uneven::pipeline
