#include "hybrid_astar.hpp"
#include "ompl_planner.hpp"

namespace uneven::frontend {

std::unique_ptr<FrontEnd> make_front_end(const config::FrontEndOptions& config,
                                         const mapping::TerrainMap& map) {
  if (config.frontend.planner == config::FrontEndKind::kHybridAStar)
    return std::make_unique<HybridAStar>(config, map);
  return std::make_unique<OmplFrontEnd>(config, map);
}

}  // namespace uneven::frontend
