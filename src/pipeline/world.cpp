#include "uneven/pipeline/world.hpp"

#include "uneven/core/error.hpp"
#include "uneven/mapping/components.hpp"

namespace uneven::pipeline {

World::World(const std::string& terrain_path, const config::Config& config,
             const WorldOptions& options)
    : terrain_path_(terrain_path) {
  mapping::ObtainOptions oo;
  oo.cache_path = options.cache_path;
  oo.rebuild = options.rebuild;
  oo.no_rebuild = options.no_rebuild;
  oo.jobs = options.jobs;
  oo.progress = options.progress;
  std::vector<Point3> points;
  mapping::PoseMap pm = mapping::obtain_map(terrain_path, config, oo, &report_, &points);
  map_ = std::make_unique<mapping::TerrainMap>(std::move(pm), config.limits,
                                               config.mapping.unknown_policy);
  ground_ = std::make_unique<tracking::Ground>(points, config.mapping);
}

std::vector<PosePair> scenario_pairs(const config::Scenario& sc, const World& world) {
  std::vector<PosePair> pairs;
  switch (sc.pairs.kind) {
    case config::PairSource::Kind::kRandom:
      pairs = mapping::draw_random_pairs(world.map(), sc.pairs.count, sc.pairs.seed,
                                         sc.pairs.min_distance_m, sc.path);
      break;
    case config::PairSource::Kind::kList:
    case config::PairSource::Kind::kFile:
      pairs = sc.pairs.list;
      break;
    case config::PairSource::Kind::kNone:
      throw InputError(sc.path + ": the scenario has no pairs (add pairs: list, file or random)");
  }
  if (pairs.empty()) throw InputError(sc.path + ": the scenario's pair list is empty");
  return pairs;
}

}  // namespace uneven::pipeline
