#include "guide_chain.hpp"

#include <algorithm>
#include <cmath>

namespace uneven::frontend {
namespace {

/// Where a repair aims, in metres along the guide from the stuck pose, nearest first; how many
/// poses it tries there; how many repairs a chain may ask for before the whole pair goes to
/// the tree.
constexpr double kRepairReachM[] = {4.0, 8.0};
constexpr int kRepairTargets = 2;
constexpr int kMaxRepairs = 8;

/// A station: a point of the guide and its tangent heading.
struct Station {
  double x, y, yaw, s;
};

/// Stations every `step` of arc length along the polyline (its first and last points included),
/// each headed along the chord between the polyline's points `step` before and after it, which
/// smooths the lattice's 45-degree zigzag.
std::vector<Station> stations_along(const std::vector<std::array<double, 2>>& guide, double step) {
  std::vector<double> along(guide.size(), 0.0);
  for (std::size_t k = 1; k < guide.size(); ++k)
    along[k] =
        along[k - 1] + std::hypot(guide[k][0] - guide[k - 1][0], guide[k][1] - guide[k - 1][1]);
  const double total = along.back();
  const auto point_at = [&](double s) {
    s = std::clamp(s, 0.0, total);
    const auto it = std::upper_bound(along.begin(), along.end(), s);
    const std::size_t k = std::min<std::size_t>(
        guide.size() - 2,
        static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - along.begin() - 1)));
    const double len = along[k + 1] - along[k];
    const double f = len > 0.0 ? (s - along[k]) / len : 0.0;
    return std::array<double, 2>{guide[k][0] + f * (guide[k + 1][0] - guide[k][0]),
                                 guide[k][1] + f * (guide[k + 1][1] - guide[k][1])};
  };
  std::vector<Station> out;
  const int n = std::max(1, static_cast<int>(std::ceil(total / step)));
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(total, i * step);
    const auto p = point_at(s), a = point_at(s - step), b = point_at(s + step);
    out.push_back({p[0], p[1], std::atan2(b[1] - a[1], b[0] - a[0]), s});
  }
  return out;
}

/// A pose near a station: moved across the guide [m] and turned [rad].
struct Offset {
  double across, turn;
};
Pose2 offset_pose(const Station& s, const Offset& o) {
  return {s.x - o.across * std::sin(s.yaw), s.y + o.across * std::cos(s.yaw),
          wrap_angle(s.yaw + o.turn)};
}

}  // namespace

GuideChain chain_along_guide(
    const std::vector<std::array<double, 2>>& guide, const Pose2& start, const Pose2& goal,
    double station_m, double look_m, const std::function<bool(const Pose2&)>& valid,
    const std::function<bool(const Pose2&, const Pose2&)>& joinable,
    const std::function<std::vector<Pose2>(const Pose2&, const Pose2&)>& repair) {
  GuideChain out;
  if (guide.size() < 2) return out;
  const std::vector<Station> st = stations_along(guide, station_m);
  const int last = static_cast<int>(st.size()) - 1;
  // Stations ahead, farthest first, denser near: a long join skips many stations, a short one
  // rounds a corner.
  std::vector<int> ahead;
  const int far = std::max(1, static_cast<int>(std::lround(look_m / station_m)));
  for (int d = far; d >= 1; d = d > 8 ? d * 2 / 3 : d - 1) ahead.push_back(d);
  // Offsets at a station, nearest the guide first. A shortest path in the plane hugs
  // obstacles, where the pose on it may not be valid.
  std::vector<Offset> offsets;
  for (const double a : {0.0, -0.3, 0.3, -0.6, 0.6})
    for (const double t : {0.0, -0.2, 0.2, -0.4, 0.4}) offsets.push_back({a, t});
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& p, const Offset& q) {
    return std::abs(p.across) / 0.3 + std::abs(p.turn) / 0.2 <
           std::abs(q.across) / 0.3 + std::abs(q.turn) / 0.2;
  });
  out.poses.push_back(start);
  int at = 0;
  while (at < last) {
    bool moved = false;
    bool goal_tried = false;
    for (const int d : ahead) {
      const int j = std::min(last, at + d);
      if (j == last) {
        if (goal_tried) continue;
        goal_tried = true;
        ++out.joins_tried;
        if (joinable(out.poses.back(), goal)) {
          out.poses.push_back(goal);
          return out;
        }
        continue;
      }
      for (const Offset& o : offsets) {
        const Pose2 p = offset_pose(st[static_cast<std::size_t>(j)], o);
        if (!valid(p)) continue;
        ++out.joins_tried;
        if (joinable(out.poses.back(), p)) {
          out.poses.push_back(p);
          at = j;
          moved = true;
          break;
        }
      }
      if (moved) break;
    }
    // A search to a pose a few metres on, the goal itself when that is near.
    for (const double reach_m : kRepairReachM) {
      if (moved || out.repairs + out.repairs_failed >= kMaxRepairs) break;
      const int j = std::min(last, at + static_cast<int>(std::lround(reach_m / station_m)));
      int asked = 0;
      for (const Offset& o : offsets) {
        if (asked == kRepairTargets) break;
        const Pose2 p = j == last ? goal : offset_pose(st[static_cast<std::size_t>(j)], o);
        if (j != last && !valid(p)) continue;
        ++asked;
        std::vector<Pose2> way = repair(out.poses.back(), p);
        if (way.empty()) {
          ++out.repairs_failed;
          if (j == last) break;
          continue;
        }
        ++out.repairs;
        out.poses.insert(out.poses.end(), way.begin(), way.end());
        if (j == last) {
          out.poses.back() = goal;
          return out;
        }
        at = j;
        moved = true;
        break;
      }
    }
    if (!moved) {
      out.stuck_at_m = st[static_cast<std::size_t>(at)].s;
      out.poses.clear();
      return out;
    }
  }
  return out;
}

}  // namespace uneven::frontend
