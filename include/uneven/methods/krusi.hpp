#pragma once
/// The method `krusi`: Krüsi et al., "Driving on Point Clouds: Motion Planning, Trajectory
/// Optimization, and Terrain Assessment in Generic Nonplanar Environments" (J. Field Robotics
/// 34(5), 2017; COMPETITORS.md section 3). Terrain assessed per pose by the pose map (the same
/// validity as the proposed front end: roll, pitch and roughness limits at the pose), the search
/// frontend::make_krusi_search on forward (Dubins) curves, and the offset-graph optimisation
/// (backend::optimize_offsets). Untimed, like the original: a path with its curvature, no
/// tracking; with methods.krusi.speed_profile: curvature_limited (this tool's addition) the
/// cubic B-spline of the path's vertices, timed by a curvature-limited speed profile, which is
/// checked and tracked like every timed method.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/methods/method.hpp"

namespace uneven::methods {

std::unique_ptr<Method> make_krusi(const config::Config& config, const mapping::TerrainMap& map);

/// A point of a planar curve: position, unit tangent, signed curvature and arc length.
struct CurvePoint {
  double x, y, tx, ty, kappa, s;
};

/// The uniform cubic B-spline whose control points are the vertices, with a phantom 2 P0 - P1 at
/// each end so that it starts at the first vertex along the first edge with zero curvature (and
/// ends likewise); `per_edge` samples per span, curvature from the analytic derivatives. At a
/// vertex where the polygon turns by theta between legs of length L its curvature is
/// 2 sin(theta / 2) / (L cos^2(theta / 2)): the discrete (Menger) curvature over cos^2(theta / 2).
std::vector<CurvePoint> bspline_curve(const Path& vertices, int per_edge);

/// The speed at each point of a curve: the vehicle's limit v_max, at most sqrt(a_lat / |kappa|),
/// at most `v_end` at both ends, and within `accel` [m/s^2] of its neighbours along the arc
/// length (forward and backward passes).
std::vector<double> curvature_limited_speeds(const std::vector<CurvePoint>& curve, double v_max,
                                             double a_lat, double accel, double v_end);

}  // namespace uneven::methods
