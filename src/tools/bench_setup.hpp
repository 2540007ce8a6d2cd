#pragma once
// What both benchmark programs set up: a scenario (with its pair count overridden), its world and
// its pairs in the local frame.
#include <memory>
#include <string>
#include <vector>

#include "uneven/config/scenario.hpp"
#include "uneven/pipeline/world.hpp"

namespace uneven::bench_tools {

struct Setup {
  config::Scenario scenario;
  std::unique_ptr<pipeline::World> world;
  std::vector<PosePair> local_pairs;  ///< in the map's local frame, where the planner works
};

/// `pairs_override` > 0 replaces the scenario's count of random pairs.
inline Setup load_setup(const std::string& path, const std::vector<std::string>& sets,
                        int pairs_override) {
  Setup s{config::load_scenario(path, "", sets), nullptr, {}};
  if (pairs_override > 0) s.scenario.pairs.count = pairs_override;
  pipeline::WorldOptions wo;
  wo.progress = false;
  s.world = std::make_unique<pipeline::World>(s.scenario.terrain, s.scenario.config, wo);
  for (const PosePair& p : pipeline::scenario_pairs(s.scenario, *s.world))
    s.local_pairs.push_back(s.world->frame().to_local(p));
  return s;
}

}  // namespace uneven::bench_tools
