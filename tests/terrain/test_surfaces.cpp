// Several surfaces over the same ground (issue 35): a plane under a ramp is found where they
// overlap; a single hilly surface, steep or not, is not.
#include <gtest/gtest.h>

#include <cmath>

#include "uneven/terrain/surfaces.hpp"

namespace uneven::terrain {
namespace {

constexpr std::array<double, 4> kArea{-5.0, 5.0, -5.0, 5.0};

/// A floor at z = 0 over the area, and a ramp rising from z = 1 to 3 over x in [0, 4), y in
/// [-1, 1) (a bridge, two storeys): every 2 cm, offset by 1 cm so that no point lies on a cell
/// border.
std::vector<Point3> floor_under_ramp() {
  std::vector<Point3> pts;
  for (int i = 0; i < 500; ++i)
    for (int j = 0; j < 500; ++j) {
      const double x = -4.99 + 0.02 * i, y = -4.99 + 0.02 * j;
      pts.push_back({static_cast<float>(x), static_cast<float>(y), 0.0f});
      if (i >= 250 && i < 450 && j >= 200 && j < 300)
        pts.push_back(
            {static_cast<float>(x), static_cast<float>(y), static_cast<float>(1.0 + 0.5 * x)});
    }
  return pts;
}

TEST(SurfaceLayers, FindsTheRampOverTheFloor) {
  const SurfaceLayers s = find_surface_layers(floor_under_ramp(), kArea, 0.2, 0.5);
  EXPECT_EQ(s.cell_m, 0.2);
  EXPECT_EQ(s.cells_with_points, 2500u);
  // The ramp covers 4 x 2 m = 200 cells of 0.2 m.
  EXPECT_EQ(s.cells_layered, 200u);
  EXPECT_DOUBLE_EQ(s.share(), 0.08);
  EXPECT_NEAR(s.box[0], 0.0, 1e-9);
  EXPECT_NEAR(s.box[1], 4.0, 1e-9);
  EXPECT_NEAR(s.box[2], -1.0, 1e-9);
  EXPECT_NEAR(s.box[3], 1.0, 1e-9);
  EXPECT_EQ(s.lowest_z[0], 0.0);
  EXPECT_EQ(s.lowest_z[1], 0.0);
  EXPECT_NEAR(s.highest_z[0], 1.005, 1e-6);  // the first ramp points, at x = 0.01
  EXPECT_NEAR(s.highest_z[1], 2.995, 1e-6);
  // A gap of 2 m: only where the ramp is more than 2 m above the floor, x > 2.
  const SurfaceLayers high = find_surface_layers(floor_under_ramp(), kArea, 0.2, 2.0);
  EXPECT_EQ(high.cells_layered, 100u);
  EXPECT_NEAR(high.box[0], 2.0, 1e-9);
  // Larger than the ramp's top: nothing.
  EXPECT_EQ(find_surface_layers(floor_under_ramp(), kArea, 0.2, 3.1).cells_layered, 0u);
}

TEST(SurfaceLayers, OneHillySurfaceIsOne) {
  // Hills up to 4 m and a 70 degree escarpment: steep cells span more than the gap but their
  // heights are continuous.
  std::vector<Point3> pts;
  for (double x = -5.0; x < 5.0; x += 0.02)
    for (double y = -5.0; y < 5.0; y += 0.02) {
      const double z = 2.0 * std::sin(x) * std::cos(0.7 * y) + 2.75 * std::max(0.0, x - 3.0);
      pts.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    }
  const SurfaceLayers s = find_surface_layers(pts, kArea, 0.2, 0.5);
  EXPECT_EQ(s.cells_with_points, 2500u);
  EXPECT_EQ(s.cells_layered, 0u);
  EXPECT_EQ(s.share(), 0.0);
}

TEST(SurfaceLayers, CoarsensCellsOnLargeAreas) {
  const std::vector<Point3> pts{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 5.0f}};
  const SurfaceLayers s = find_surface_layers(pts, {0.0, 10000.0, 0.0, 10000.0}, 0.2, 0.5);
  EXPECT_LE(std::ceil(10000.0 / s.cell_m) * std::ceil(10000.0 / s.cell_m), 4e6);
  EXPECT_EQ(s.cells_layered, 1u);
  EXPECT_EQ(s.cells_with_points, 1u);
}

}  // namespace
}  // namespace uneven::terrain
