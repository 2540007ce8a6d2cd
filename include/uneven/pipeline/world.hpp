#pragma once
/// The terrain a scenario plans on, built once and shared read-only by every pair: the pose map
/// (loaded from its cache or built), its traversability under the configured limits, and the
/// simulator's ground (the preprocessed cloud, independent of the map's grid).
#include <memory>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/mapping/query.hpp"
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
  World(const std::string& terrain_path, const config::Config& config,
        const WorldOptions& options);

  const std::string& terrain_path() const { return terrain_path_; }
  const mapping::TerrainMap& map() const { return *map_; }
  const tracking::Ground& ground() const { return *ground_; }
  /// How the map was obtained: cloud statistics, cache path and identity, timings.
  const mapping::ObtainReport& report() const { return report_; }

 private:
  std::string terrain_path_;
  std::unique_ptr<mapping::TerrainMap> map_;
  std::unique_ptr<tracking::Ground> ground_;
  mapping::ObtainReport report_;
};

/// The scenario's pairs on this world: the listed ones, or drawn at random from the largest
/// traversable region (CONTRACT.md section 6). Throws InputError when there are none.
std::vector<PosePair> scenario_pairs(const config::Scenario& scenario, const World& world);

}  // namespace uneven::pipeline
