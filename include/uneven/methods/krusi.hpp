#pragma once
/// The method `krusi`: Krüsi et al., "Driving on Point Clouds: Motion Planning, Trajectory
/// Optimization, and Terrain Assessment in Generic Nonplanar Environments" (J. Field Robotics
/// 34(5), 2017; COMPETITORS.md section 3). Terrain assessed per pose by the pose map (the same
/// validity as the proposed front end: roll, pitch and roughness limits at the pose), the search
/// frontend::make_krusi_search on forward (Dubins) curves, and the offset-graph optimisation
/// (backend::optimize_offsets). Untimed, like the original: a path with its curvature, no
/// tracking; with methods.krusi.speed_profile: curvature_limited (this tool's addition) a cubic
/// Hermite curve through the path's vertices, timed by a curvature-limited speed profile, which
/// is checked and tracked like every timed method.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/methods/method.hpp"

namespace uneven::methods {

std::unique_ptr<Method> make_krusi(const config::Config& config, const mapping::TerrainMap& map);

/// The speed at each vertex of a path (vertices every few decimetres): the vehicle's limit
/// v_max, at most sqrt(a_lat / kappa) where the discrete curvature is kappa, `v_end` at both
/// ends, and within `accel` [m/s^2] of its neighbours (forward and backward passes).
std::vector<double> curvature_limited_speeds(const Path& vertices, double v_max, double a_lat,
                                             double accel, double v_end);

}  // namespace uneven::methods
