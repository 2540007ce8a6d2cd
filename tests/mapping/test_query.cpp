#include <gtest/gtest.h>

#include <cmath>

#include "map_fixtures.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/mapping/components.hpp"

namespace uneven::mapping {
namespace {

/// Every channel of a sample, in a fixed order, with its gradient.
std::vector<std::pair<double, Eigen::Vector3d>> channels(const TerrainSample& s) {
  return {{s.z, s.d_z},
          {s.sigma, s.d_sigma},
          {s.a, s.d_a},
          {s.b, s.d_b},
          {s.c, s.d_c},
          {s.cos_phi_x, s.d_cos_phi_x},
          {s.cos_phi_y, s.d_cos_phi_y},
          {s.sin_vphi_x, s.d_sin_vphi_x},
          {s.sin_vphi_y, s.d_sin_vphi_y},
          {s.cos_xi, s.d_cos_xi}};
}

/// Central differences of every channel against the analytic gradient at one pose.
void check_gradient(const TerrainMap& map, double x, double y, double yaw) {
  TerrainSample s;
  ASSERT_TRUE(map.sample(x, y, yaw, s));
  const auto analytic = channels(s);
  auto values = [&map](const std::vector<double>& pose) {
    TerrainSample at;
    EXPECT_TRUE(map.sample(pose[0], pose[1], pose[2], at));
    std::vector<double> v;
    for (const auto& c : channels(at)) v.push_back(c.first);
    return v;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const auto fd = test::central_difference(values, {x, y, yaw}, static_cast<std::size_t>(axis));
    for (size_t c = 0; c < analytic.size(); ++c) {
      const double an = analytic[c].second[axis];
      EXPECT_NEAR(an, fd[c], test::fd_tolerance(fd[c], 1e-5))
          << "channel " << c << " axis " << axis << " at (" << x << ", " << y << ", " << yaw << ")";
    }
  }
}

class QueryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { map_ = new TerrainMap(test::hills_map()); }
  static void TearDownTestSuite() { delete map_; }
  static TerrainMap* map_;
};
TerrainMap* QueryTest::map_ = nullptr;

TEST_F(QueryTest, GradientsMatchFiniteDifferencesAtRandomPoses) {
  Rng rng(11);
  for (int i = 0; i < 200; ++i)
    check_gradient(*map_, rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9), rng.uniform(-kPi, kPi));
}

TEST_F(QueryTest, GradientsAtCellBordersAndTheYawWrap) {
  const GridSpec& g = map_->spec();
  // Cell borders lie midway between the interpolation knots (cell centres).
  for (int i = 5; i < 35; i += 7) {
    const double xb = g.x_min + i * g.xy_resolution;
    const double yb = g.y_min + (i + 3) * g.xy_resolution;
    check_gradient(*map_, xb, 0.13, 0.4);
    check_gradient(*map_, -0.21, yb, -1.1);
    check_gradient(*map_, xb, yb, g.yaw_min + 3 * g.yaw_resolution);  // a yaw cell border
  }
  // The ring seam lies between the last and the first yaw cell, around +-pi.
  for (double yaw : {kPi - 1e-3, -kPi + 1e-3, kPi, -kPi, 3 * kPi + 0.01})
    check_gradient(*map_, 0.31, -0.27, yaw);
}

TEST_F(QueryTest, YawWrapsPeriodically) {
  TerrainSample a, b;
  ASSERT_TRUE(map_->sample(0.2, 0.3, 0.5, a));
  ASSERT_TRUE(map_->sample(0.2, 0.3, 0.5 + 4 * kPi, b));
  EXPECT_NEAR(a.z, b.z, 1e-9);
  EXPECT_NEAR(a.a, b.a, 1e-9);
  ASSERT_TRUE(map_->sample(0.2, 0.3, kPi - 1e-9, a));
  ASSERT_TRUE(map_->sample(0.2, 0.3, -kPi + 1e-9, b));
  EXPECT_NEAR(a.z, b.z, 1e-6);  // continuous across the seam
}

TEST_F(QueryTest, CellCentresReturnStoredValues) {
  const GridSpec& g = map_->spec();
  for (int ix : {3, 17, 30})
    for (int k : {0, 5, 15}) {
      TerrainSample s;
      ASSERT_TRUE(map_->sample(g.x_center(ix), g.y_center(ix), g.yaw_center(k), s));
      const CellValue& c = map_->pose_map().at(ix, ix, k);
      EXPECT_NEAR(s.z, c.z, 1e-6);
      EXPECT_NEAR(s.a, c.a, 1e-6);
      EXPECT_NEAR(s.sigma, c.sigma, 1e-6);
    }
}

TEST_F(QueryTest, ASampleIsTheWeightedSumOfItsEightCorners) {
  // The definition of trilinear interpolation, written out independently of the factorised form
  // the query computes: sum over the corners of the product of the three axis weights.
  const GridSpec& g = map_->spec();
  ASSERT_TRUE(g.yaw_periodic);
  const PoseMap& cells = map_->pose_map();
  Rng rng(23);
  for (int n = 0; n < 200; ++n) {
    const double x = rng.uniform(-0.9, 0.9), y = rng.uniform(-0.9, 0.9);
    const double yaw = rng.uniform(-kPi, kPi);
    const double ux = (x - g.x_min) / g.xy_resolution - 0.5;
    const double uy = (y - g.y_min) / g.xy_resolution - 0.5;
    double ut = (yaw - g.yaw_min) / g.yaw_resolution - 0.5;
    ut -= g.nyaw * std::floor(ut / g.nyaw);
    const int ix = static_cast<int>(std::floor(ux)), iy = static_cast<int>(std::floor(uy));
    const int it = static_cast<int>(std::floor(ut));
    ASSERT_TRUE(ix >= 0 && iy >= 0 && ix + 1 < g.nx && iy + 1 < g.ny);
    const double fx = ux - ix, fy = uy - iy, ft = ut - it;
    double z = 0, sigma = 0, a = 0, b = 0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
          const double w = (i ? fx : 1 - fx) * (j ? fy : 1 - fy) * (k ? ft : 1 - ft);
          const CellValue& c = cells.at(ix + i, iy + j, (it + k) % g.nyaw);
          z += w * c.z;
          sigma += w * c.sigma;
          a += w * c.a;
          b += w * c.b;
        }
    TerrainSample s;
    ASSERT_TRUE(map_->sample(x, y, yaw, s));
    EXPECT_NEAR(s.z, z, 1e-12);
    EXPECT_NEAR(s.sigma, sigma, 1e-12);
    EXPECT_NEAR(s.a, a, 1e-12);
    EXPECT_NEAR(s.b, b, 1e-12);
    // The front end's value-only query (behind can_stand) blends the same corners: gravity
    // along the body from its a, b equals that from the sample's.
    double along = 0.0;
    map_->can_stand(x, y, yaw, &along);
    const double t = s.a * std::cos(yaw) + s.b * std::sin(yaw);
    EXPECT_NEAR(along, kGravity * std::abs(t) * s.c / std::sqrt(1.0 - t * t), 1e-12);
  }
}

TEST_F(QueryTest, FactorsMatchTheBodyFrame) {
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    TerrainSample s;
    const double yaw = rng.uniform(-kPi, kPi);
    ASSERT_TRUE(map_->sample(rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9), yaw, s));
    const Eigen::Vector3d zb(s.a, s.b, s.c);
    const Eigen::Vector3d xyaw(std::cos(yaw), std::sin(yaw), 0),
        yyaw(-std::sin(yaw), std::cos(yaw), 0);
    const Eigen::Vector3d yb = zb.cross(xyaw).normalized();
    const Eigen::Vector3d xb = yb.cross(zb);
    EXPECT_NEAR(s.cos_phi_x, xb.dot(xyaw), 1e-9);
    EXPECT_NEAR(s.cos_phi_y, yb.dot(yyaw), 1e-9);
    EXPECT_NEAR(s.sin_vphi_x, xb.z(), 1e-9);
    EXPECT_NEAR(s.sin_vphi_y, yb.z(), 1e-9);
    EXPECT_NEAR(s.cos_xi, zb.z(), 1e-12);
  }
}

TEST_F(QueryTest, OffMapAndNonFiniteQueriesAreReported) {
  TerrainSample s;
  s.z = 123.0;
  EXPECT_FALSE(map_->sample(1.2, 0.0, 0.0, s));
  EXPECT_FALSE(map_->sample(0.0, -1.01, 0.0, s));
  EXPECT_FALSE(map_->sample(std::nan(""), 0.0, 0.0, s));
  EXPECT_FALSE(map_->sample(0.0, 0.0, INFINITY, s));
  EXPECT_EQ(s.z, 123.0);
  EXPECT_FALSE(map_->traversable(5.0, 0.0, 0.0));
  EXPECT_FALSE(map_->traversable_any_yaw(0.0, 5.0));
}

TEST(Factors, VerticalNormalStaysFinite) {
  TerrainSample s;
  s.a = 1.0;
  s.b = 0.0;
  s.d_a = Eigen::Vector3d(1, 0, 0);
  for (double yaw : {0.0, 1.0, kPi / 2}) {
    terrain_factors(yaw, s);
    for (const auto& [v, g] : channels(s)) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_TRUE(g.allFinite());
    }
  }
}

TEST(Traversability, SteepAndRoughCellsAreBlocked) {
  // A plane steeper than acos(c_min) = 36.9 degrees on the left half, level on the right.
  const auto pts =
      test::sample_surface([](double x, double) { return x < 0 ? -0.9 * x : 0.0; }, 1.5, 0.02);
  auto m = test::small_grid();
  const TerrainMap map(build_pose_map(pts, m, 0, false), config::LimitsConfig{}, m.unknown_policy);
  EXPECT_FALSE(map.traversable(-0.6, 0.0, 0.0));  // 42 degrees
  EXPECT_TRUE(map.traversable(0.6, 0.0, 1.0));
  EXPECT_FALSE(map.traversable_any_yaw(-0.6, 0.3));
  const auto comp = largest_free_component(map);
  EXPECT_GT(comp.size(), 300u);
  for (auto col : comp) EXPECT_GT(map.spec().x_center(static_cast<int>(col / map.spec().ny)), -0.2);
}

TEST(Traversability, CellValidIsTheCellRuleWithStandstillOnThatCellsPlane) {
  // A 30 degree plane rising along x: traversable (c_min 0.8 is 36.9 degrees), and gravity along
  // the body is g sin 30 = 4.9 m/s^2 heading up or down it, 0 heading across it.
  const double slope = std::tan(30.0 * kPi / 180.0);
  const auto pts = test::sample_surface([slope](double x, double) { return slope * x; }, 1.5, 0.02);
  auto m = test::small_grid();
  config::LimitsConfig limits;
  limits.a_lon_mps2 = 3.0;
  const TerrainMap map(build_pose_map(pts, m, 0, false), limits, m.unknown_policy);
  EXPECT_TRUE(map.cell_valid(0.1, 0.2, 0.0, false));
  EXPECT_FALSE(map.cell_valid(0.1, 0.2, 0.0, true));
  EXPECT_FALSE(map.cell_valid(0.1, 0.2, kPi, true));
  EXPECT_TRUE(map.cell_valid(0.1, 0.2, kPi / 2, true));
  EXPECT_FALSE(map.cell_valid(5.0, 0.0, kPi / 2, false));  // off the map
  EXPECT_FALSE(map.cell_valid(0.1, NAN, 0.0, false));
  // Everywhere the cell rule is traversable() itself, and standstill is the rule on the pose's
  // own cell: the interpolated can_stand agrees wherever the eight corners do not straddle it.
  Rng rng(7);
  int differ = 0, both = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = rng.uniform(-0.7, 0.7), y = rng.uniform(-0.7, 0.7);
    const double yaw = rng.uniform(-kPi, kPi);
    EXPECT_EQ(map.cell_valid(x, y, yaw, false), map.traversable(x, y, yaw));
    double along = 0.0;
    map.can_stand(x, y, yaw, &along);
    if (std::abs(along - limits.a_lon_mps2) < 0.2) continue;  // near the bound
    ++both;
    differ += map.cell_valid(x, y, yaw, true) != (map.traversable(x, y, yaw) && along <= 3.0);
  }
  EXPECT_GT(both, 1500);
  EXPECT_EQ(differ, 0);
}

TEST(Traversability, UnknownPolicy) {
  // Points only on the right half: the left half is unknown ground.
  auto pts = test::sample_surface([](double, double) { return 0.0; }, 1.2, 0.02);
  std::vector<Point3> right;
  for (const auto& p : pts)
    if (p.x > 0) right.push_back(p);
  auto m = test::small_grid();
  m.unknown_policy = config::UnknownPolicy::kOccupied;
  const TerrainMap occ(build_pose_map(right, m, 0, false), config::LimitsConfig{},
                       m.unknown_policy);
  const TerrainMap fre(build_pose_map(right, m, 0, false), config::LimitsConfig{},
                       config::UnknownPolicy::kFree);
  EXPECT_FALSE(occ.traversable(-0.7, 0.0, 0.0));
  EXPECT_TRUE(fre.traversable(-0.7, 0.0, 0.0));
  EXPECT_TRUE(occ.traversable(0.7, 0.0, 0.0));
  EXPECT_GT(occ.fractions().unknown, 0.3);
}

TEST(RandomPairs, DeterministicAndInsideTheComponent) {
  const TerrainMap map = test::hills_map();
  const auto a = draw_random_pairs(map, 20, 4, 0.8, "test");
  const auto b = draw_random_pairs(map, 20, 4, 0.8, "test");
  const auto c = draw_random_pairs(map, 20, 5, 0.8, "test");
  ASSERT_EQ(a.size(), 20u);
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start.x, b[i].start.x);
    EXPECT_EQ(a[i].goal.yaw, b[i].goal.yaw);
    differs |= a[i].start.x != c[i].start.x;
    EXPECT_GE(std::hypot(a[i].goal.x - a[i].start.x, a[i].goal.y - a[i].start.y), 0.8);
    EXPECT_TRUE(map.traversable_any_yaw(a[i].start.x, a[i].start.y));
    EXPECT_TRUE(map.traversable_any_yaw(a[i].goal.x, a[i].goal.y));
    EXPECT_GE(a[i].start.yaw, -kPi);
    EXPECT_LT(a[i].start.yaw, kPi);
  }
  EXPECT_TRUE(differs);
  EXPECT_THROW(draw_random_pairs(map, 5, 1, 50.0, "test"), InputError);
}

}  // namespace
}  // namespace uneven::mapping
