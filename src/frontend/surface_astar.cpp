#include "uneven/frontend/surface_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "uneven/core/text.hpp"

namespace uneven::frontend {

double diagonal_distance_3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double d[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d, d + 3);
  return std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]);
}

SurfaceAStarResult surface_astar(const mapping::SurfaceGrid& surface, double sx, double sy,
                                 double gx, double gy, const SurfaceAStarOptions& options) {
  SurfaceAStarResult r;
  int si, sj, gi, gj;
  if (!surface.cell_of(sx, sy, si, sj) || !surface.ground(si, sj)) {
    r.status = PlanStatus::kInvalidStart;
    r.message = "start: no surface under it";
    return r;
  }
  if (!surface.cell_of(gx, gy, gi, gj) || !surface.ground(gi, gj)) {
    r.status = PlanStatus::kInvalidGoal;
    r.message = "goal: no surface under it";
    return r;
  }
  const int nx = surface.nx(), ny = surface.ny();
  auto point = [&](int i, int j) {
    const Eigen::Vector2d c = surface.centre(i, j);
    return Eigen::Vector3d(c.x(), c.y(), surface.height(i, j));
  };
  const Eigen::Vector3d goal = point(gi, gj);
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(n, -1);
  std::vector<unsigned char> closed(n, 0);
  auto id = [ny](int i, int j) { return static_cast<std::int64_t>(i) * ny + j; };
  // Their f, in cells: g and the heuristic in cell units, and the bias of the node being
  // expanded (their getCustomCost reads the current node, not the neighbour) in metres.
  const double cell = surface.cell_m();
  auto f_of = [&](int i, int j, double gv, int pi, int pj) {
    return (gv + options.heuristic_factor * diagonal_distance_3d(point(i, j), goal)) / cell +
           options.field_bias * surface.field(pi, pj) +
           options.height_bias * surface.height(pi, pj);
  };
  struct Entry {
    double f;
    std::int64_t id;
    double g;
    bool operator>(const Entry& o) const { return f > o.f || (f == o.f && id > o.id); }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[static_cast<std::size_t>(id(si, sj))] = 0.0;
  open.push({f_of(si, sj, 0.0, si, sj), id(si, sj), 0.0});
  const std::int64_t target = id(gi, gj);
  bool found = false;
  while (!open.empty()) {
    const std::int64_t cur = open.top().id;
    const std::size_t cu = static_cast<std::size_t>(cur);
    if (closed[cu] || open.top().g > g[cu]) {  // expanded, or superseded by a better g
      open.pop();
      continue;
    }
    open.pop();
    closed[cu] = 1;
    if (cur == target) {
      found = true;
      break;
    }
    if (++r.expansions > options.max_expansions) break;
    const int i = static_cast<int>(cur / ny), j = static_cast<int>(cur % ny);
    const Eigen::Vector3d p = point(i, j);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if (di == 0 && dj == 0) continue;
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx || b >= ny || !surface.passable(i, j, a, b)) continue;
        const std::size_t nb = static_cast<std::size_t>(id(a, b));
        const double gv = g[cu] + (point(a, b) - p).norm();
        if (gv >= g[nb]) continue;
        // A better g reopens a closed node, as theirs does (the bias is inconsistent).
        g[nb] = gv;
        parent[nb] = cur;
        closed[nb] = 0;
        open.push({f_of(a, b, gv, i, j), id(a, b), gv});
      }
  }
  if (!found) {
    r.status = PlanStatus::kNoPath;
    r.message = r.expansions > options.max_expansions
                    ? printf_text("no surface path within %lld expansions", options.max_expansions)
                    : "no surface path: the goal's cell is not connected to the start's";
    return r;
  }
  for (std::int64_t c = target; c >= 0; c = parent[static_cast<std::size_t>(c)])
    r.points.push_back(point(static_cast<int>(c / ny), static_cast<int>(c % ny)));
  std::reverse(r.points.begin(), r.points.end());
  r.status = PlanStatus::kOk;
  return r;
}

}  // namespace uneven::frontend
