#pragma once
// What both benchmark programs set up: a scenario (with its pair count overridden), its world and
// its pairs in the local frame.
#include <CLI/CLI.hpp>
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

/// The arguments both programs take.
struct SetupOptions {
  std::string scenario;
  int pairs = -1;  ///< > 0 replaces the scenario's count of random pairs
  std::vector<std::string> sets;
};

inline void add_setup_options(CLI::App& app, SetupOptions& o) {
  app.add_option("scenario", o.scenario, "Scenario YAML")->required();
  app.add_option("--pairs", o.pairs, "Random pairs (overrides the scenario's count)");
  app.add_option("--set", o.sets, "Override a configuration key: KEY=VALUE (repeatable)");
}

inline Setup load_setup(const SetupOptions& o) {
  Setup s{config::load_scenario(o.scenario, "", o.sets), nullptr, {}};
  if (o.pairs > 0) s.scenario.pairs.count = o.pairs;
  pipeline::WorldOptions wo;
  wo.progress = false;
  s.world = std::make_unique<pipeline::World>(s.scenario.terrain, s.scenario.config, wo);
  for (const PosePair& p : pipeline::scenario_pairs(s.scenario, *s.world))
    s.local_pairs.push_back(s.world->frame().to_local(p));
  return s;
}

}  // namespace uneven::bench_tools
