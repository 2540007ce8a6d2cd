#include "xy_guide.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace uneven::frontend {
namespace {

/// Along the motion: how far from a wall a step costs more, and how much more next to one
/// (without, field-mountain's chains needed 2.3 local trees per pair, with 0.4); and the
/// heuristic's inflation there, a guide within 1.5 times the shortest in a seventh of the
/// expansions (2 271 against 12 309 per pair; 1.0 and 2.0 measured, issue 32).
constexpr double kClearanceM = 1.0;
constexpr double kClearanceWeight = 2.0;
constexpr double kAlongMotionInflation = 1.5;

}  // namespace

XyGuide xy_guide(const mapping::TerrainMap& map, const Pose2& start, const Pose2& goal,
                 const std::array<double, 4>& box, double step_m, long long max_expansions,
                 GuideRule rule, const std::function<bool(const Pose2&)>& pose_valid) {
  XyGuide out;
  const mapping::GridSpec& g = map.spec();
  const int nx = std::max(1, static_cast<int>(std::floor((box[1] - box[0]) / step_m)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor((box[3] - box[2]) / step_m)) + 1);
  const auto node_of = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::lround((x - box[0]) / step_m)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::lround((y - box[2]) / step_m)), 0, ny - 1);
    return static_cast<std::int64_t>(i) * ny + j;
  };
  // Per node and move axis (E-W, NE-SW, N-S, NW-SE): -1 untested, 0 blocked, 1 free. With
  // kSomeYaw the axis is ignored (slot 0) and the first free yaw ends the test.
  const int axes = rule == GuideRule::kAlongMotion ? 4 : 1;
  std::vector<std::int8_t> passable(static_cast<std::size_t>(nx) * ny * axes, -1);
  const auto is_passable = [&](std::int64_t n, int axis) {
    std::int8_t& p = passable[static_cast<std::size_t>(n * axes + (axes == 1 ? 0 : axis))];
    if (p < 0) {
      const double x = box[0] + static_cast<double>(n / ny) * step_m;
      const double y = box[2] + static_cast<double>(n % ny) * step_m;
      p = 0;
      if (g.contains(x, y)) {
        const int ix = std::min(g.nx - 1, static_cast<int>((x - g.x_min) / g.xy_resolution));
        const int iy = std::min(g.ny - 1, static_cast<int>((y - g.y_min) / g.xy_resolution));
        if (axes == 1) {
          for (int k = 0; k < g.nyaw && p == 0; ++k) p = map.cell_traversable(ix, iy, k) ? 1 : 0;
        } else {
          const double yaw = axis * kPi / 4.0;
          p = pose_valid({x, y, yaw}) || pose_valid({x, y, yaw - kPi}) ? 1 : 0;
        }
      }
    }
    return p == 1;
  };
  // Along the motion, a step near a wall costs more: the path keeps to the middle of passages,
  // where a car has room to turn, instead of hugging their corners. 0 far from walls (nodes
  // blocked at every axis, or off the box), 1 next to one.
  const int reach =
      rule == GuideRule::kAlongMotion ? static_cast<int>(std::ceil(kClearanceM / step_m)) : 0;
  std::vector<float> crowd(reach > 0 ? passable.size() / axes : 0, -1.0f);
  const auto wall = [&](int i, int j) {
    if (i < 0 || i >= nx || j < 0 || j >= ny) return true;
    const std::int64_t n = static_cast<std::int64_t>(i) * ny + j;
    for (int a = 0; a < axes; ++a)
      if (is_passable(n, a)) return false;
    return true;
  };
  const auto crowding = [&](std::int64_t n) -> double {
    if (reach == 0) return 0.0;
    float& c = crowd[static_cast<std::size_t>(n)];
    if (c < 0.0f) {
      const int i = static_cast<int>(n / ny), j = static_cast<int>(n % ny);
      double nearest = kClearanceM;
      for (int di = -reach; di <= reach; ++di)
        for (int dj = -reach; dj <= reach; ++dj) {
          const double d = step_m * std::hypot(di, dj);
          if (d < nearest && wall(i + di, j + dj)) nearest = d;
        }
      c = static_cast<float>(1.0 - nearest / kClearanceM);
    }
    return c;
  };
  const std::int64_t s = node_of(start.x, start.y), t = node_of(goal.x, goal.y);
  for (int a = 0; a < axes; ++a) {  // the endpoints are valid poses
    passable[static_cast<std::size_t>(s * axes + a)] = 1;
    passable[static_cast<std::size_t>(t * axes + a)] = 1;
  }
  const double tx = box[0] + static_cast<double>(t / ny) * step_m;
  const double ty = box[2] + static_cast<double>(t % ny) * step_m;
  const double inflation = rule == GuideRule::kAlongMotion ? kAlongMotionInflation : 1.0;
  const auto heuristic = [&](std::int64_t n) {
    return inflation * std::hypot(box[0] + static_cast<double>(n / ny) * step_m - tx,
                                  box[2] + static_cast<double>(n % ny) * step_m - ty);
  };
  std::vector<double> cost(passable.size(), std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(passable.size(), -1);
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[static_cast<std::size_t>(s)] = 0.0;
  open.push({heuristic(s), s});
  bool reached = false;
  while (!open.empty() && out.expansions < max_expansions) {
    const auto [f, n] = open.top();
    open.pop();
    const double c = cost[static_cast<std::size_t>(n)];
    if (f > c + heuristic(n) + 1e-9) continue;  // a stale entry
    ++out.expansions;
    if (n == t) {
      reached = true;
      break;
    }
    const int i = static_cast<int>(n / ny), j = static_cast<int>(n % ny);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if ((di == 0 && dj == 0) || i + di < 0 || i + di >= nx || j + dj < 0 || j + dj >= ny)
          continue;
        const std::int64_t m = static_cast<std::int64_t>(i + di) * ny + (j + dj);
        // The axis of the move (di, dj) and of its opposite: 0 E-W, 1 NE-SW, 2 N-S, 3 NW-SE.
        const int axis = dj == 0 ? 0 : di == 0 ? 2 : di == dj ? 1 : 3;
        if (!is_passable(m, axis)) continue;
        const double cm = c + step_m * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0) *
                                  (1.0 + kClearanceWeight * crowding(m));
        if (cm < cost[static_cast<std::size_t>(m)]) {
          cost[static_cast<std::size_t>(m)] = cm;
          parent[static_cast<std::size_t>(m)] = n;
          open.push({cm + heuristic(m), m});
        }
      }
  }
  if (!reached) return out;
  for (std::int64_t n = t; n >= 0; n = parent[static_cast<std::size_t>(n)])
    out.points.push_back({box[0] + static_cast<double>(n / ny) * step_m,
                          box[2] + static_cast<double>(n % ny) * step_m});
  std::reverse(out.points.begin(), out.points.end());
  out.points.front() = {start.x, start.y};
  out.points.back() = {goal.x, goal.y};
  return out;
}

}  // namespace uneven::frontend
