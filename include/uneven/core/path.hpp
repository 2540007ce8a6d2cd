#pragma once
/// Value types between the front end and the back end.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven {

/// A planar path: poses along the curve, densely enough that straight interpolation between
/// neighbours stays on it (spacing at most the front end's validity-checking step).
using Path = std::vector<Pose2>;

/// Arc length of a path [m].
double path_length(const Path& path);

/// Points at equal arc length along a polyline: the first and the last kept, ceil(length /
/// spacing) pieces (at least one), each inner point interpolated on its segment. `dist(a, b)` and
/// `lerp(a, b, w)` work on the point type (planar poses, 3-d points).
template <typename Point, typename Dist, typename Lerp>
std::vector<Point> resample_evenly(const std::vector<Point>& line, double spacing, Dist dist,
                                   Lerp lerp) {
  std::vector<double> s(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i) s[i] = s[i - 1] + dist(line[i - 1], line[i]);
  const double total = s.back();
  const int pieces = std::max(1, static_cast<int>(std::ceil(total / spacing - 1e-9)));
  std::vector<Point> out{line.front()};
  std::size_t seg = 1;
  for (int k = 1; k < pieces; ++k) {
    const double target = total * k / pieces;
    while (seg + 1 < line.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    out.push_back(lerp(line[seg - 1], line[seg], len > 0.0 ? (target - s[seg - 1]) / len : 0.0));
  }
  out.push_back(line.back());
  return out;
}

/// A stretch of a path driven in one direction: +1 forward (moving along the heading), -1 reverse.
struct PathSegment {
  Path poses;
  int direction = 1;
};

/// The shortest stretch between stops worth driving [m]: shorter ones are nudges that three
/// quintic pieces of millimetres cannot shape (split_at_cusps joins them to a neighbour; the
/// front end does not make them where it can tell).
constexpr double kMinStretchM = 0.05;

/// Splits a path at its cusps, where the motion changes sign relative to the heading; the cusp
/// pose ends one segment and starts the next. A step's direction is the sign of its chord along
/// the mean heading of its ends (exact on arcs and lines), so the cusp poses must be in the path
/// (the front ends put them there). Yaw is unwrapped along the whole path, so the segments'
/// yaws join continuously. Zero-length steps take the direction of the step before. A stretch
/// shorter than kMinStretchM joins its neighbour (a nudge the back end cannot shape, not a
/// manoeuvre).
std::vector<PathSegment> split_at_cusps(const Path& path);

/// Arc length of the path's reversing stretches (split_at_cusps) [m].
double reverse_length(const Path& path);

/// What the back end starts from (DESIGN.md section 3): interior and boundary waypoints by arc
/// length, an unwrapped yaw sequence, a total time and boundary conditions.
struct InitialGuess {
  std::vector<Eigen::Vector2d> xy;  ///< M + 1 waypoints, first = start, last = goal [m]
  std::vector<double> yaw;          ///< Omega + 1 unwrapped yaw waypoints [rad]
  double total_time_s = 0.0;        ///< T0 = time_factor * length / mean speed [s]
  Eigen::Vector2d start_velocity = Eigen::Vector2d::Zero();  ///< [m/s], along the start heading
  Eigen::Vector2d goal_velocity = Eigen::Vector2d::Zero();   ///< [m/s], along the goal heading
  double length_m = 0.0;
  int direction = 1;  ///< +1 forward, -1 reverse (velocities against the heading)
  int xy_pieces() const { return static_cast<int>(xy.size()) - 1; }
  int yaw_pieces() const { return static_cast<int>(yaw.size()) - 1; }
};

}  // namespace uneven
