#include "xy_guide.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace uneven::frontend {

XyGuide xy_guide(const mapping::TerrainMap& map, const Pose2& start, const Pose2& goal,
                 const std::array<double, 4>& box, double step_m, long long max_expansions) {
  XyGuide out;
  const mapping::GridSpec& g = map.spec();
  const int nx = std::max(1, static_cast<int>(std::floor((box[1] - box[0]) / step_m)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor((box[3] - box[2]) / step_m)) + 1);
  const auto node_of = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::lround((x - box[0]) / step_m)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::lround((y - box[2]) / step_m)), 0, ny - 1);
    return static_cast<std::int64_t>(i) * ny + j;
  };
  // -1 untested, 0 blocked at every yaw, 1 free at some yaw. The first free yaw ends the test.
  std::vector<std::int8_t> passable(static_cast<std::size_t>(nx) * ny, -1);
  const auto is_passable = [&](std::int64_t n) {
    std::int8_t& p = passable[static_cast<std::size_t>(n)];
    if (p < 0) {
      const double x = box[0] + static_cast<double>(n / ny) * step_m;
      const double y = box[2] + static_cast<double>(n % ny) * step_m;
      p = 0;
      if (g.contains(x, y)) {
        const int ix = std::min(g.nx - 1, static_cast<int>((x - g.x_min) / g.xy_resolution));
        const int iy = std::min(g.ny - 1, static_cast<int>((y - g.y_min) / g.xy_resolution));
        for (int k = 0; k < g.nyaw && p == 0; ++k) p = map.cell_traversable(ix, iy, k) ? 1 : 0;
      }
    }
    return p == 1;
  };
  const std::int64_t s = node_of(start.x, start.y), t = node_of(goal.x, goal.y);
  passable[static_cast<std::size_t>(s)] = 1;  // the endpoints are valid poses
  passable[static_cast<std::size_t>(t)] = 1;
  const double tx = box[0] + static_cast<double>(t / ny) * step_m;
  const double ty = box[2] + static_cast<double>(t % ny) * step_m;
  const auto heuristic = [&](std::int64_t n) {
    return std::hypot(box[0] + static_cast<double>(n / ny) * step_m - tx,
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
        if (!is_passable(m)) continue;
        const double cm = c + step_m * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0);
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
