#pragma once
// Small analytic terrains and maps for the mapping tests.
#include <cmath>
#include <functional>

#include "uneven/config/config.hpp"
#include "uneven/core/random.hpp"
#include "uneven/mapping/builder.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::test {

/// Dense jittered samples of z = f(x, y) over the square [-half, half]^2.
inline std::vector<Point3> sample_surface(const std::function<double(double, double)>& f,
                                          double half, double spacing, std::uint64_t seed = 1) {
  Rng rng(seed);
  std::vector<Point3> pts;
  const int n = static_cast<int>(std::ceil(2 * half / spacing));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -half + (i + rng.uniform()) * spacing;
      const double y = -half + (j + rng.uniform()) * spacing;
      pts.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(f(x, y))});
    }
  return pts;
}

/// Mapping parameters for a small test grid over [-1, 1]^2.
inline config::MappingConfig small_grid() {
  config::MappingConfig m;
  m.bounds = {-1, 1, -1, 1};
  m.xy_resolution = 0.05;
  m.yaw_cells = 16;
  return m;
}

/// A map of smooth hills (for gradient tests): z = 0.15 sin(1.3 x) cos(0.9 y) + 0.1 x.
inline mapping::TerrainMap hills_map(int jobs = 0) {
  const auto pts = sample_surface(
      [](double x, double y) { return 0.15 * std::sin(1.3 * x) * std::cos(0.9 * y) + 0.1 * x; },
      1.5, 0.01);
  const auto m = small_grid();
  return mapping::TerrainMap(mapping::build_pose_map(pts, m, jobs, false), config::LimitsConfig{},
                             m.unknown_policy);
}

}  // namespace uneven::test
