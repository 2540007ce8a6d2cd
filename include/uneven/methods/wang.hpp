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

/// Planar kinematics of a 3-channel (x, y, z) trajectory every `dt` seconds and at the end,
/// heading along the horizontal velocity (held, starting from `start_yaw`, where the speed is
/// below 1 mm/s), unwrapped.
std::vector<KinematicSample> kinematics_along_velocity(const PiecewiseQuintic& xyz, double dt,
                                                       double start_yaw);

}  // namespace uneven::methods
