#pragma once
// Private to the front-end module: a shortest path in the plane over the xy cells a robot can
// stand on at some heading, to guide the sampling planners' samples into the passages between
// obstacles (issue 32). A guide, not a plan: the tree still checks every motion.
#include <array>
#include <vector>

#include "uneven/core/types.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::frontend {

struct XyGuide {
  std::vector<std::array<double, 2>> points;  ///< start ... goal, `step_m` apart; empty: none
  long long expansions = 0;                   ///< A* expansions spent
};

/// A* (8-connected, Euclidean cost and heuristic) from start to goal over a lattice of `step_m`
/// inside the box [x0, x1] x [y0, y1], a node passable when its map column is traversable at some
/// yaw. Gives up (empty points) after `max_expansions` or when the goal cannot be reached.
XyGuide xy_guide(const mapping::TerrainMap& map, const Pose2& start, const Pose2& goal,
                 const std::array<double, 4>& box, double step_m, long long max_expansions);

}  // namespace uneven::frontend
