#pragma once
/// Value types between the front end and the back end.
#include <Eigen/Core>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven {

/// A planar path: poses along the curve, densely enough that straight interpolation between
/// neighbours stays on it (spacing at most the front end's validity-checking step).
using Path = std::vector<Pose2>;

/// Arc length of a path [m].
double path_length(const Path& path);

/// What the back end starts from (DESIGN.md section 3): interior and boundary waypoints by arc
/// length, an unwrapped yaw sequence, a total time and boundary conditions.
struct InitialGuess {
  std::vector<Eigen::Vector2d> xy;   ///< M + 1 waypoints, first = start, last = goal [m]
  std::vector<double> yaw;           ///< Omega + 1 unwrapped yaw waypoints [rad]
  double total_time_s = 0.0;         ///< T0 = time_factor * length / mean speed [s]
  Eigen::Vector2d start_velocity = Eigen::Vector2d::Zero();  ///< [m/s], along the start heading
  Eigen::Vector2d goal_velocity = Eigen::Vector2d::Zero();   ///< [m/s], along the goal heading
  double length_m = 0.0;
  int xy_pieces() const { return static_cast<int>(xy.size()) - 1; }
  int yaw_pieces() const { return static_cast<int>(yaw.size()) - 1; }
};

}  // namespace uneven
