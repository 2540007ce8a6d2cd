#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "map_fixtures.hpp"
#include "uneven/mapping/plane_fit.hpp"
#include "uneven/mapping/point_index.hpp"

namespace uneven::mapping {
namespace {

TEST(PlaneFit, TiltedPlaneGivesTheClosedFormNormalAndHeight) {
  // z = tan(alpha) x: unit normal (-sin alpha, 0, cos alpha). A plane is fitted exactly whatever
  // the sampling, so the tolerances only absorb float storage (1e-7 relative) and the mean
  // position of the jittered samples inside the ellipsoid (about spacing / sqrt(n) = 1e-3 m in
  // x, i.e. tan(alpha) * 1e-3 in z).
  const double alpha = 0.35;
  const auto pts =
      test::sample_surface([&](double x, double) { return std::tan(alpha) * x; }, 1.0, 0.01);
  const PointIndex index(pts, 0.1);
  config::MappingConfig m;
  const PlaneFitter fitter(index, m);
  for (double yaw : {0.0, 0.7, 2.0, -2.5}) {
    const PlaneFit f = fitter.fit_pose(0.1, -0.2, yaw);
    EXPECT_FALSE(f.unknown);
    EXPECT_NEAR(f.a, -std::sin(alpha), 1e-4) << yaw;
    EXPECT_NEAR(f.b, 0.0, 1e-4) << yaw;
    EXPECT_NEAR(f.c, std::cos(alpha), 1e-4) << yaw;
    EXPECT_LT(f.sigma, 1e-6);
    // The query point is shifted by forward_offset * (x_b.x, x_b.y) from (0.1, -0.2).
    const Eigen::Vector3d zb(-std::sin(alpha), 0.0, std::cos(alpha));
    const Eigen::Vector3d yb =
        zb.cross(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)).normalized();
    const Eigen::Vector3d xb = yb.cross(zb);
    const double px = 0.1 + 0.12 * xb.x();
    EXPECT_NEAR(f.z, std::tan(alpha) * px, 2e-3) << yaw;
  }
}

TEST(PlaneFit, SineHillsMatchTheAnalyticNormal) {
  // z = A sin(kx) cos(ky): the fit over a 0.2 m ellipsoid averages the curvature; with
  // A k^2 = 0.2 1/m the normal's bias is below A k^2 e^2 = 8e-3 and the height's below
  // A k^2 e^2 / 2 = 4e-3, hence the tolerances.
  const double A = 0.2, k = 1.0;
  auto f = [&](double x, double y) { return A * std::sin(k * x) * std::cos(k * y); };
  const auto pts = test::sample_surface(f, 1.5, 0.01);
  const PointIndex index(pts, 0.1);
  config::MappingConfig m;
  m.forward_offset_m = 0.0;  // fit centred on the query so the closed form is at (x, y)
  const PlaneFitter fitter(index, m);
  Rng rng(3);
  for (int i = 0; i < 30; ++i) {
    const double x = rng.uniform(-0.8, 0.8), y = rng.uniform(-0.8, 0.8), yaw = rng.uniform(-3, 3);
    const PlaneFit fit = fitter.fit_pose(x, y, yaw);
    const double gx = A * k * std::cos(k * x) * std::cos(k * y);
    const double gy = -A * k * std::sin(k * x) * std::sin(k * y);
    const Eigen::Vector3d n = Eigen::Vector3d(-gx, -gy, 1.0).normalized();
    EXPECT_NEAR(fit.a, n.x(), 8e-3);
    EXPECT_NEAR(fit.b, n.y(), 8e-3);
    EXPECT_NEAR(fit.z, f(x, y), 4e-3);
  }
}

TEST(PlaneFit, DegenerateNeighbourhoods) {
  std::vector<Point3> pts = {{0.0f, 0.0f, 0.0f}, {3.0f, 3.0f, 0.0f}};
  const PointIndex index(pts, 0.1);
  config::MappingConfig m;
  m.forward_offset_m = 0.0;
  m.min_points = 1;
  const PlaneFitter one(index, m);
  // One point: no plane; the authors' rule gives sigma 1 and a horizontal normal (occupied).
  const PlaneFit f1 = one.fit_pose(0.0, 0.0, 0.0);
  EXPECT_FALSE(f1.unknown);
  EXPECT_EQ(f1.points, 1);
  EXPECT_DOUBLE_EQ(f1.sigma, 1.0);
  EXPECT_DOUBLE_EQ(f1.a, 1.0);
  EXPECT_DOUBLE_EQ(f1.c, 0.0);
  // Empty ellipsoid: flat and unknown at the nearest point's height.
  const PlaneFit f0 = one.fit_pose(1.5, 1.5, 0.0);
  EXPECT_TRUE(f0.unknown);
  EXPECT_DOUBLE_EQ(f0.c, 1.0);
  EXPECT_TRUE(std::isfinite(f0.z));
  // With the default min_points (3) a single point is unknown ground.
  m.min_points = 3;
  const PlaneFitter three(index, m);
  EXPECT_TRUE(three.fit_pose(0.0, 0.0, 0.0).unknown);
  // Collinear points fix no plane.
  std::vector<Point3> line;
  for (int i = 0; i < 20; ++i) line.push_back({0.01f * i - 0.1f, 0.0f, 0.0f});
  const PointIndex line_index(line, 0.1);
  const PlaneFitter collinear(line_index, m);
  const PlaneFit fl = collinear.fit_pose(0.0, 0.0, 0.0);
  EXPECT_TRUE(fl.unknown);
  EXPECT_TRUE(std::isfinite(fl.a) && std::isfinite(fl.sigma));
}

TEST(Builder, ThreadCountDoesNotChangeTheValues) {
  const TerrainMap a = test::hills_map(1);
  const TerrainMap b = test::hills_map(2);
  const auto ca = a.pose_map().cells();
  const auto cb = b.pose_map().cells();
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_EQ(0, std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(CellValue)));
  EXPECT_EQ(0, std::memcmp(a.pose_map().flags().data(), b.pose_map().flags().data(), ca.size()));
}

TEST(PlaneFit, SurfaceChoiceOnAFloorUnderARamp) {
  // A floor at z = 0 and, over x in [0, 2], a flat deck at z = 1.5 (a bridge): under the deck
  // `lowest` fits the floor and `highest` the deck, flat either way; off the deck all three
  // agree on the floor.
  std::vector<Point3> pts;
  for (double x = -1.0; x <= 3.0; x += 0.02)
    for (double y = -1.0; y <= 1.0; y += 0.02) {
      pts.push_back({static_cast<float>(x), static_cast<float>(y), 0.0f});
      if (x >= 0.0 && x <= 2.0) pts.push_back({static_cast<float>(x), static_cast<float>(y), 1.5f});
    }
  const PointIndex index(pts, 0.1);
  config::MappingConfig m;
  m.surface = config::SurfaceChoice::kLowest;
  const PlaneFit low = PlaneFitter(index, m).fit_pose(1.0, 0.0, 0.3);
  m.surface = config::SurfaceChoice::kHighest;
  const PlaneFit high = PlaneFitter(index, m).fit_pose(1.0, 0.0, 0.3);
  EXPECT_NEAR(low.z, 0.0, 1e-6);
  EXPECT_NEAR(high.z, 1.5, 1e-6);
  EXPECT_NEAR(low.c, 1.0, 1e-9);
  EXPECT_NEAR(high.c, 1.0, 1e-9);
  for (const auto choice : {config::SurfaceChoice::kNearest, config::SurfaceChoice::kLowest,
                            config::SurfaceChoice::kHighest}) {
    m.surface = choice;
    EXPECT_NEAR(PlaneFitter(index, m).fit_pose(-0.6, 0.0, 0.0).z, 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace uneven::mapping
