#include <algorithm>
#include <cmath>
#include <cstdio>

#include "uneven/core/text.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/mapping/components.hpp"

namespace uneven::frontend {

double turning_radius(const config::VehicleConfig& v) {
  return v.wheelbase_m / std::tan(v.max_steer_rad);
}

bool PoseChecker::segment_valid(const Pose2& a, const Pose2& b, double pad_xy,
                                double pad_yaw) const {
  const mapping::GridSpec& g = map_.spec();
  const double x0 = std::min(a.x, b.x) - pad_xy, x1 = std::max(a.x, b.x) + pad_xy;
  const double y0 = std::min(a.y, b.y) - pad_xy, y1 = std::max(a.y, b.y) + pad_xy;
  if (!std::isfinite(x0 + x1 + y0 + y1) || x0 < g.x_min || y0 < g.y_min || x1 > g.x_max() ||
      y1 > g.y_max())
    return false;
  const double inv = 1.0 / g.xy_resolution;
  const int ix0 = static_cast<int>((x0 - g.x_min) * inv),
            ix1 = std::min(g.nx - 1, static_cast<int>((x1 - g.x_min) * inv));
  const int iy0 = static_cast<int>((y0 - g.y_min) * inv),
            iy1 = std::min(g.ny - 1, static_cast<int>((y1 - g.y_min) * inv));
  if (rule_ == config::OccupancyRule::kAnyYaw) {
    for (int ix = ix0; ix <= ix1; ++ix)
      for (int iy = iy0; iy <= iy1; ++iy)
        if (!map_.column_traversable(ix, iy)) return false;
    return !standstill_ || map_.can_stand(b.x, b.y, b.yaw);
  }
  // Yaw range along the unwrapped short way from a to b, padded; at most a few cells.
  const double dyaw = wrap_angle(b.yaw - a.yaw);
  const double yaw_lo = a.yaw + std::min(0.0, dyaw) - pad_yaw;
  const double yaw_hi = a.yaw + std::max(0.0, dyaw) + pad_yaw;
  const int cells =
      std::min(g.nyaw, static_cast<int>(std::ceil((yaw_hi - yaw_lo) / g.yaw_resolution)) + 1);
  const int k0 = g.yaw_cell(yaw_lo), k_end = g.yaw_cell(yaw_hi);
  for (int ix = ix0; ix <= ix1; ++ix)
    for (int iy = iy0; iy <= iy1; ++iy) {
      int k = k0;
      for (int n = 0; n < cells; ++n) {
        if (!map_.cell_traversable(ix, iy, k)) return false;
        if (k == k_end) break;
        k = g.yaw_periodic ? (k + 1) % g.nyaw : std::min(k + 1, g.nyaw - 1);
      }
    }
  return map_.interpolated_traversable(b.x, b.y, b.yaw, standstill_);
}

namespace {
/// Why a pose is not valid, or empty when it is.
std::string why_invalid(const PoseChecker& c, const Pose2& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw)) return "not finite";
  if (!c.map().in_bounds(p.x, p.y)) return "outside the map";
  if (c.valid(p.x, p.y, p.yaw)) return "";
  char buf[200];
  double along = 0.0;
  if (c.traversable(p.x, p.y, p.yaw) && !c.map().can_stand(p.x, p.y, p.yaw, &along)) {
    std::snprintf(
        buf, sizeof buf,
        "on ground too steep along its heading to stand still (gravity along the body %.2f m/s^2 > "
        "limits.a_lon_mps2; frontend.require_standstill)",
        along);
    return buf;
  }
  mapping::TerrainSample s;
  c.map().sample(p.x, p.y, p.yaw, s);
  std::snprintf(buf, sizeof buf, "on non-traversable ground (cos xi %.3f, sigma %.4f)", s.c,
                s.sigma);
  return buf;
}
}  // namespace

FrontEndResult check_endpoints(const PoseChecker& checker, const Pose2& start, const Pose2& goal) {
  FrontEndResult r;
  const std::string ws = why_invalid(checker, start);
  if (!ws.empty()) {
    r.status = PlanStatus::kInvalidStart;
    // No coordinates: the front end plans in the map's local frame, the user reads the cloud's.
    r.message = "start is " + ws;
    return r;
  }
  const std::string wg = why_invalid(checker, goal);
  if (!wg.empty()) {
    r.status = PlanStatus::kInvalidGoal;
    r.message = "goal is " + wg;
    return r;
  }
  if (std::hypot(goal.x - start.x, goal.y - start.y) < 1e-6 &&
      std::abs(wrap_angle(goal.yaw - start.yaw)) < 1e-6) {
    r.status = PlanStatus::kInvalidGoal;
    r.message = "goal equals the start";
    return r;
  }
  // Known without search: the whole budget would be spent finding nothing.
  if (checker.map().region(start.x, start.y) != checker.map().region(goal.x, goal.y)) {
    r.status = PlanStatus::kNoPath;
    r.message =
        "start and goal lie in separate regions of traversable ground (no path at any "
        "heading; found before search)";
    return r;
  }
  r.status = PlanStatus::kOk;
  return r;
}

std::string closed_pocket_reason(const mapping::TerrainMap& map, const Pose2& start,
                                 const Pose2& goal) {
  // A map with region labels has answered in check_endpoints already.
  if (map.region(start.x, start.y) != mapping::TerrainMap::kRegionUnknown) return "";
  const double cell_area = map.spec().xy_resolution * map.spec().xy_resolution;
  const auto max_cells = static_cast<std::int64_t>(kPocketAreaM2 / cell_area);
  const mapping::Pocket pocket =
      mapping::closed_pocket(map, start.x, start.y, goal.x, goal.y, max_cells);
  if (pocket.point < 0) return "";
  const bool at_goal = pocket.point == 1;
  return printf_text(
      "the %s lies in a closed pocket of %.2f m^2 of ground free at some heading, without the %s "
      "(no path at any heading)",
      at_goal ? "goal" : "start", static_cast<double>(pocket.cells) * cell_area,
      at_goal ? "start" : "goal");
}

long long first_invalid_pose(const PoseChecker& checker, const Path& path, double step_m) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!checker.valid(path[i].x, path[i].y, path[i].yaw)) return static_cast<long long>(i);
    if (i + 1 == path.size()) break;
    const Pose2& a = path[i];
    const Pose2& b = path[i + 1];
    const double d = std::hypot(b.x - a.x, b.y - a.y);
    const int n = static_cast<int>(std::ceil(d / step_m));
    const double dyaw = wrap_angle(b.yaw - a.yaw);
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (!checker.cells_valid(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * dyaw))
        return static_cast<long long>(i);
    }
  }
  return -1;
}

}  // namespace uneven::frontend
