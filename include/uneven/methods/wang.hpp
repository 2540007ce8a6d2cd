#pragma once
/// The method `wang`: Wang et al., "Towards Efficient Trajectory Generation for Ground Robots
/// beyond 2D Environment" (arXiv 2302.03323; COMPETITORS.md section 2), reduced to one surface
/// per xy cell: the surface, travel cost and penalty field (mapping::SurfaceGrid), A* on the
/// surface cells (frontend::surface_astar) and the penalty MINCO in (x, y, z)
/// (backend::optimize_penalty_minco); heading from the velocity.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/methods/method.hpp"

namespace uneven::methods {

std::unique_ptr<Method> make_wang(const config::Config& config, const mapping::TerrainMap& map);

}  // namespace uneven::methods
