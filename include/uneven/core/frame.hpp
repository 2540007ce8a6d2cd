#pragma once
/// The two frames of a terrain (CONTRACT.md section 12): the cloud's own frame, in which the user
/// gives and reads every pose (often UTM, coordinates of 1e5..1e7 m), and the local frame the
/// mapping, cache, planner and simulator work in, a translation of it by `origin` so that
/// coordinates stay small enough for single-precision storage.
#include <array>
#include <cmath>
#include <string>

#include "uneven/core/types.hpp"

namespace uneven {

struct TerrainFrame {
  /// Position of the local origin in the cloud's frame [m].
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  /// The map area in the cloud's frame: [x_min, x_max, y_min, y_max] [m], whole cells.
  std::array<double, 4> bounds{0.0, 0.0, 0.0, 0.0};
  /// Points kept from the cloud, cloud frame: [x0, x1, y0, y1, z0, z1]; +-inf where unbounded.
  std::array<double, 6> crop_box{-INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY};
  bool origin_auto = false, bounds_auto = false, crop_auto = false;  ///< how each was chosen

  Pose2 to_local(const Pose2& p) const { return {p.x - origin[0], p.y - origin[1], p.yaw}; }
  Pose2 to_world(const Pose2& p) const { return {p.x + origin[0], p.y + origin[1], p.yaw}; }
  PosePair to_local(const PosePair& p) const { return {p.id, to_local(p.start), to_local(p.goal)}; }
  PosePair to_world(const PosePair& p) const { return {p.id, to_world(p.start), to_world(p.goal)}; }
  double world_x(double x) const { return x + origin[0]; }
  double world_y(double y) const { return y + origin[1]; }
  double world_z(double z) const { return z + origin[2]; }
  /// The map area in the local frame.
  std::array<double, 4> local_bounds() const {
    return {bounds[0] - origin[0], bounds[1] - origin[0], bounds[2] - origin[1],
            bounds[3] - origin[1]};
  }
  bool contains_world(double x, double y) const {
    return x >= bounds[0] && x <= bounds[1] && y >= bounds[2] && y <= bounds[3];
  }
};

/// Axis-aligned extent of a set of points [m], in whichever frame they were added.
struct Extent3 {
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY};
  std::array<double, 3> hi{-INFINITY, -INFINITY, -INFINITY};
  std::size_t points = 0;

  void add(double x, double y, double z) {
    const double v[3] = {x, y, z};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
    ++points;
  }
  bool empty() const { return points == 0; }
  double size(int axis) const { return empty() ? 0.0 : hi[axis] - lo[axis]; }
  /// "x [a, b], y [c, d], z [e, f] m" with enough digits for UTM coordinates.
  std::string text() const;
};

/// "[x0, x1] x [y0, y1]" [m] with enough digits for UTM coordinates.
std::string area_text(const std::array<double, 4>& bounds);

}  // namespace uneven
