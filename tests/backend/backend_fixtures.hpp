#pragma once
// Maps and initial guesses for the back-end tests.
#include <cmath>

#include "../mapping/map_fixtures.hpp"
#include "uneven/frontend/initial_guess.hpp"

namespace uneven::test {

/// A straight path from a to b (heading along the segment), densely sampled.
inline Path straight_path(Eigen::Vector2d a, Eigen::Vector2d b) {
  Path p;
  const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  for (int i = 0; i <= 200; ++i) {
    const Eigen::Vector2d q = a + (b - a) * (i / 200.0);
    p.push_back({q.x(), q.y(), yaw});
  }
  return p;
}

/// A gentle S-curve from (-0.8, -0.3) to (0.8, 0.3) with headings following it.
inline Path s_path() {
  Path p;
  for (int i = 0; i <= 300; ++i) {
    const double u = i / 300.0;
    const double x = -0.8 + 1.6 * u, y = 0.3 * std::sin(kPi * (u - 0.5));
    const double dy = 0.3 * kPi * std::cos(kPi * (u - 0.5)) / 1.6;
    p.push_back({x, y, std::atan2(dy, 1.0)});
  }
  return p;
}

/// A map of a plane z = tan(alpha) x over [-half, half]^2.
inline mapping::TerrainMap plane_map(double alpha, double half, double res = 0.05) {
  const auto pts =
      sample_surface([alpha](double x, double) { return std::tan(alpha) * x; }, half + 0.5, 0.02);
  config::MappingConfig m;
  m.bounds = {-half, half, -half, half};
  m.xy_resolution = res;
  m.yaw_cells = 32;
  return mapping::TerrainMap(mapping::build_pose_map(pts, m, 0, false), config::LimitsConfig{},
                             m.unknown_policy);
}

}  // namespace uneven::test
