#pragma once
// Terrains and references shared by the tracking tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "uneven/core/trajectory.hpp"
#include "uneven/core/types.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::test {

/// A plane (z rises with x at `tilt`), 6 m square, dense enough for the default ellipsoid.
inline std::vector<Point3> plane_points(double tilt, double size_m = 6.0) {
  terrain::SceneOptions so;
  so.kind = terrain::SceneKind::kPlane;
  so.size_m = size_m;
  so.density = 900.0;
  so.tilt_rad = tilt;
  return terrain::generate_scene(so).points;
}

/// A smooth drive: speed ramps 0.05 -> v_cruise in 1 s, holds, ramps down; curvature follows
/// kappa(t). Integrated finely, returned as time-stamped poses every 0.01 s.
template <typename Kappa>
inline std::vector<TimedPose> drive(double v_cruise, double duration, Kappa kappa, double x0 = -2.0,
                                    double y0 = -1.0) {
  std::vector<TimedPose> poses;
  double x = x0, y = y0, yaw = 0.0;
  const double h = 0.001;
  for (int i = 0; i * h <= duration + 1e-12; ++i) {
    const double t = i * h;
    const double ramp = std::min({1.0, t / 1.0, (duration - t) / 1.0});
    const double v = 0.05 + (v_cruise - 0.05) * 0.5 * (1 - std::cos(kPi * std::max(0.0, ramp)));
    if (i % 10 == 0) poses.push_back({t, x, y, yaw});
    x += v * std::cos(yaw) * h;
    y += v * std::sin(yaw) * h;
    yaw += v * kappa(t) * h;
  }
  return poses;
}

/// The tests' feasible S-curve: 0.4 m/s for 8 s, kappa = 1.2 sin(0.8 t) (below kappa_max 2.1).
inline std::vector<TimedPose> s_curve_poses() {
  return drive(0.4, 8.0, [](double t) { return 1.2 * std::sin(0.8 * t); });
}

}  // namespace uneven::test
