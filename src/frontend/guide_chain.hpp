#pragma once
// Private to the front-end module: a path along an xy guide without a tree (issue 32). Poses are
// placed on the guide, headed along it, and joined by whatever curves the caller checks; the
// sampling planner is the fallback where this finds no way.
#include <array>
#include <functional>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven::frontend {

struct GuideChain {
  std::vector<Pose2> poses;   ///< start ... goal, each joinable to the next; empty: none found
  long long joins_tried = 0;  ///< calls of `joinable`
  int repairs = 0;            ///< calls of `repair` that found a way
  int repairs_failed = 0;     ///< and that did not
  double stuck_at_m = 0.0;    ///< where along the guide it found no way on (when empty) [m]
};

/// Stations every `station_m` along the guide polyline, headed along its tangent. From each kept
/// pose (the start first) the farthest of a few stations up to `look_m` ahead that `joinable`
/// reaches is kept, each station tried at the guide's pose and then at small lateral and
/// heading offsets that `valid` admits; the goal is reached exactly. From a kept pose that
/// reaches no station ahead, `repair` (a search: a manoeuvre, a way round) is asked for the
/// poses after it up to a pose a few metres on (empty: none); the chain gives up when that fails
/// too, or after kMaxRepairs.
GuideChain chain_along_guide(
    const std::vector<std::array<double, 2>>& guide, const Pose2& start, const Pose2& goal,
    double station_m, double look_m, const std::function<bool(const Pose2&)>& valid,
    const std::function<bool(const Pose2&, const Pose2&)>& joinable,
    const std::function<std::vector<Pose2>(const Pose2&, const Pose2&)>& repair);

}  // namespace uneven::frontend
