#pragma once
// Private to the front-end module: a shortest path in the plane over the xy cells a robot can
// stand on at some heading, to guide the sampling planners' samples into the passages between
// obstacles (issue 32). A guide, not a plan: the tree still checks every motion.
#include <array>
#include <functional>
#include <vector>

#include "uneven/core/types.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::frontend {

struct XyGuide {
  std::vector<std::array<double, 2>> points;  ///< start ... goal, `step_m` apart; empty: none
  long long expansions = 0;                   ///< A* expansions spent
};

/// Which poses a node of the guide's lattice admits.
enum class GuideRule {
  kSomeYaw,      ///< its map column is traversable at some yaw (a guide exists wherever a path may)
  kAlongMotion,  ///< a pose `pose_valid` admits at the heading of the move into it, forward
                 ///< or reversing: a car can drive the guide's moves, so poses on it are valid
};

/// A* (8-connected, Euclidean heuristic) from start to goal over a lattice of `step_m` inside
/// the box [x0, x1] x [y0, y1], over the nodes `rule` admits. kSomeYaw: the shortest such path
/// (cost = length). kAlongMotion: steps within 1 m of a wall cost up to 3 times their length,
/// and the heuristic is inflated by 1.5 (not the shortest: a path a car can follow, quickly).
/// Gives up (empty points) after `max_expansions` or when the goal cannot be reached.
XyGuide xy_guide(const mapping::TerrainMap& map, const Pose2& start, const Pose2& goal,
                 const std::array<double, 4>& box, double step_m, long long max_expansions,
                 GuideRule rule = GuideRule::kSomeYaw,
                 const std::function<bool(const Pose2&)>& pose_valid = {});

}  // namespace uneven::frontend
