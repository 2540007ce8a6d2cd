// The front end's curve sampling against OMPL's own Reeds-Shepp interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ompl_curves.hpp"
#include "uneven/core/random.hpp"

namespace uneven::frontend::ompl_detail {
namespace {

constexpr double kRadius = 0.57;

TEST(ReedsSheppSpace, SampledPosesAreOmplsInterpolationAtTheirArcLengths) {
  ReedsSheppSpace space(kRadius);
  Rng rng(11);
  ob::State* from = space.allocState();
  ob::State* to = space.allocState();
  ob::State* expected = space.allocState();
  std::vector<CurvePoint> points;
  int compared = 0, cusps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Pose2 a{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-M_PI, M_PI)};
    const Pose2 b{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-M_PI, M_PI)};
    set_pose(from, a);
    set_pose(to, b);
    const double length = space.sample(a, b, 0.0125, points);
    ASSERT_NEAR(length, space.distance(from, to), 1e-12);
    ASSERT_FALSE(points.empty());
    EXPECT_EQ(points.back().pose.x, b.x);
    EXPECT_EQ(points.back().pose.yaw, b.yaw);
    double previous_s = 0.0;
    for (const CurvePoint& p : points) {
      EXPECT_GT(p.s, previous_s);
      EXPECT_LE(p.s - previous_s, 0.0125 + 1e-12);
      previous_s = p.s;
      cusps += p.cusp ? 1 : 0;
      space.interpolate(from, to, p.s / length, expected);
      const Pose2 e = pose_of(expected);
      EXPECT_NEAR(p.pose.x, e.x, 1e-9);
      EXPECT_NEAR(p.pose.y, e.y, 1e-9);
      EXPECT_NEAR(std::remainder(p.pose.yaw - e.yaw, 2 * M_PI), 0.0, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(cusps, 50);  // reversing curves were among them
  space.freeState(from);
  space.freeState(to);
  space.freeState(expected);
}

TEST(ReedsSheppSpace, AWalkStopsWhereItsVisitorSaysSo) {
  ReedsSheppSpace space(kRadius);
  const Pose2 a{0, 0, 0}, b{3, 1, 1};
  std::vector<CurvePoint> all;
  const double length = space.sample(a, b, 0.01, all);
  ASSERT_GT(all.size(), 100U);
  int visited = 0;
  Pose2 last{};
  EXPECT_DOUBLE_EQ(space.walk(a, b, 0.01,
                              [&](const CurvePoint& p) {
                                last = p.pose;
                                return ++visited < 40;
                              }),
                   length);
  EXPECT_EQ(visited, 40);
  EXPECT_EQ(last.x, all[39].pose.x);
  EXPECT_EQ(last.y, all[39].pose.y);
}

}  // namespace
}  // namespace uneven::frontend::ompl_detail
