#pragma once
/// Front end: a collision-free, traversable SE(2) path from start to goal (DESIGN.md section 3)
/// that seeds the optimiser. OMPL stays inside this module's .cpp files.
#include <cstdint>
#include <memory>
#include <string>

#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/status.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::frontend {

struct FrontEndResult {
  PlanStatus status = PlanStatus::kError;
  std::string message;
  /// Dense poses from exactly the start to exactly the goal, spaced at most one validity-check
  /// step apart along the curve (empty unless status is kOk).
  Path path;
  double length_m = 0.0;
  double time_ms = 0.0;
  double first_solution_ms = 0.0;
  long long iterations = 0;  ///< planner iterations or node expansions
};

/// A front end plans many queries on one map; `plan` is const and thread-safe.
class FrontEnd {
 public:
  virtual ~FrontEnd() = default;
  /// `seed` selects the RNG stream of this query (same seed, same path).
  virtual FrontEndResult plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const = 0;
  virtual const char* name() const = 0;
};

/// Traversability as the front end sees it: inside the map, and the configured occupancy rule.
class PoseChecker {
 public:
  /// `standstill`: every pose must also be one where the robot can stand still
  /// (TerrainMap::can_stand; frontend.require_standstill).
  PoseChecker(const mapping::TerrainMap& map, config::OccupancyRule rule, bool standstill = false)
      : map_(map), rule_(rule), standstill_(standstill) {}
  /// The cell containing the pose is traversable, and so are the interpolated values the back
  /// end constrains (so a path the front end accepts is one the back end can keep).
  bool valid(double x, double y, double yaw) const {
    if (rule_ == config::OccupancyRule::kAnyYaw)
      return map_.traversable_any_yaw(x, y) && (!standstill_ || map_.can_stand(x, y, yaw));
    return map_.traversable(x, y, yaw) && map_.interpolated_traversable(x, y, yaw, standstill_);
  }
  /// valid() on the values of the pose's own cell alone (TerrainMap::cell_valid): an eighth of
  /// the cells a cold tiled map fits for valid(), for tests of many scattered poses.
  bool cell_valid(double x, double y, double yaw) const {
    if (rule_ == config::OccupancyRule::kAnyYaw) return valid(x, y, yaw);
    return map_.cell_valid(x, y, yaw, standstill_);
  }
  /// valid() without the standstill rule.
  bool traversable(double x, double y, double yaw) const {
    if (rule_ == config::OccupancyRule::kAnyYaw) return map_.traversable_any_yaw(x, y);
    return map_.traversable(x, y, yaw) && map_.interpolated_traversable(x, y, yaw);
  }
  /// The cell rule alone: what segment_valid guarantees everywhere between samples.
  bool cells_valid(double x, double y, double yaw) const {
    return rule_ == config::OccupancyRule::kYawAware ? map_.traversable(x, y, yaw)
                                                     : map_.traversable_any_yaw(x, y);
  }
  /// Every cell that the curve between two nearby samples a and b can touch is traversable:
  /// the cells meeting the (x, y, yaw) box spanned by a and b, widened by `pad_xy` [m] and
  /// `pad_yaw` [rad] for the curve's bulge between them. Checking consecutive samples this way
  /// leaves no gap (a corner of a blocked cell cannot slip between two point checks). The
  /// interpolated values (and the standstill rule, when on) are checked at b.
  bool segment_valid(const Pose2& a, const Pose2& b, double pad_xy, double pad_yaw) const;
  /// The robot can stand still at the pose (a cusp is a stop; TerrainMap::can_stand).
  bool can_stop(const Pose2& p) const { return map_.can_stand(p.x, p.y, p.yaw); }
  bool standstill() const { return standstill_; }
  const mapping::TerrainMap& map() const { return map_; }

 private:
  const mapping::TerrainMap& map_;
  config::OccupancyRule rule_;
  bool standstill_;
};

/// Pads for PoseChecker::segment_valid when samples are at most `step` [m] apart along a curve of
/// curvature at most `kappa_max` [1/m]: the sagitta kappa step^2 / 8 and half the heading change.
struct SegmentPad {
  double xy, yaw;
};
inline SegmentPad segment_pad(double step, double kappa_max) {
  return {kappa_max * step * step / 8.0 + 1e-9, 0.5 * kappa_max * step + 1e-9};
}

/// Minimum turning radius of the bicycle model, L / tan(delta_max) [m].
double turning_radius(const config::VehicleConfig& v);

/// Checks start and goal: finite, on the map, traversable, and not equal. Returns kOk or
/// kInvalidStart / kInvalidGoal with a message naming the pose and why, or kNoPath when they lie
/// in separate regions of traversable ground (TerrainMap::region), known without a search.
FrontEndResult check_endpoints(const PoseChecker& checker, const Pose2& start, const Pose2& goal);

/// The largest closed pocket that closed_pocket_reason looks for [m^2]: 200 000 cells at 5 cm.
/// A flood over open ground stops there, after about a second of fitting on a cold tiled map.
inline constexpr double kPocketAreaM2 = 500.0;
/// The front ends ask closed_pocket_reason once, when this share of their iteration (expansion)
/// budget has gone without a path: a pair that plans is rarely that slow, and one that cannot be
/// joined stops there rather than at the end.
inline constexpr long long kPocketTestDivisor = 10;

/// Why no path joins start and goal when one of them lies in a closed pocket of at most
/// kPocketAreaM2 of ground free at some heading (mapping::closed_pocket), or "" when neither
/// does, or on a map with region labels (check_endpoints has answered there, exactly).
std::string closed_pocket_reason(const mapping::TerrainMap& map, const Pose2& start,
                                 const Pose2& goal);

/// Re-checks a path densely: every pose of the path fully (PoseChecker::valid), and the cell rule
/// at poses interpolated between neighbours at most `step_m` apart. Returns the index of the
/// first invalid pose found, or -1 when all are valid.
long long first_invalid_pose(const PoseChecker& checker, const Path& path, double step_m);

/// The front end named by config.frontend.planner, planning on `map` (kept by reference).
std::unique_ptr<FrontEnd> make_front_end(const config::FrontEndOptions& config,
                                         const mapping::TerrainMap& map);

}  // namespace uneven::frontend
