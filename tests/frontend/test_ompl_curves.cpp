// The front end's curve sampling against OMPL's own Reeds-Shepp interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../backend/backend_fixtures.hpp"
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

/// The pose after driving the arc of signed length `s` [m] (negative: reversing) on a circle of
/// kRadius to the left (`left`) or to the right of the heading.
Pose2 after_arc(const Pose2& p, double s, bool left) {
  const double v = s / kRadius, r = kRadius;
  if (left)
    return {p.x + r * (std::sin(p.yaw + v) - std::sin(p.yaw)),
            p.y + r * (std::cos(p.yaw) - std::cos(p.yaw + v)), p.yaw + v};
  return {p.x + r * (std::sin(p.yaw) - std::sin(p.yaw - v)),
          p.y + r * (std::cos(p.yaw - v) - std::cos(p.yaw)), p.yaw - v};
}

/// Arc lengths of a curve's cusps.
std::vector<double> cusps_of(const ReedsSheppSpace& space, const Pose2& a, const Pose2& b) {
  std::vector<CurvePoint> points;
  space.sample(a, b, 0.0125, points);
  std::vector<double> s;
  for (const CurvePoint& p : points)
    if (p.cusp) s.push_back(p.s);
  return s;
}

TEST(CurveValidator, RefusesANudgeOfAFewCentimetresIntoTheGoal) {
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  const PoseChecker checker(map, config::OccupancyRule::kYawAware);
  auto space = std::make_shared<ReedsSheppSpace>(kRadius);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  constexpr double kStep = 0.0125;
  const Pose2 a{-0.3, 0.0, 0.2};
  // Reversing 0.6 m to the left, then forward to the right: 2 cm (a nudge), 5 mm (below a
  // check step) or 8 cm (a manoeuvre).
  const Pose2 cusp = after_arc(a, -0.6, true);
  const Pose2 nudge = after_arc(cusp, 0.02, false), wiggle = after_arc(cusp, 0.005, false),
              manoeuvre = after_arc(cusp, 0.08, false);
  for (const Pose2& b : {nudge, wiggle, manoeuvre}) {
    const std::vector<double> cusps = cusps_of(*space, a, b);
    ASSERT_EQ(cusps.size(), 1U) << "the shortest curve is the two arcs";
    ASSERT_NEAR(cusps[0], 0.6, 1e-9);
  }
  auto valid = [&](const Pose2& b, const Pose2& goal) {
    ob::ScopedState<ob::SE2StateSpace> s1(space), s2(space);
    set_pose(s1.get(), a);
    set_pose(s2.get(), b);
    const CurveValidator validator(si, *space, checker, kRadius, kStep, {9, 9, 0}, goal);
    return validator.checkMotion(s1.get(), s2.get());
  };
  EXPECT_FALSE(valid(nudge, nudge));         // the path would end with it
  EXPECT_TRUE(valid(nudge, {9, 9, 0}));      // the next curve may drive on forward
  EXPECT_TRUE(valid(wiggle, wiggle));        // below the check's resolution
  EXPECT_TRUE(valid(manoeuvre, manoeuvre));  // long enough to drive
  // Leaving the start with the nudge reversed in time is refused the same way.
  const auto from_start = [&](const Pose2& start, const Pose2& b) {
    ob::ScopedState<ob::SE2StateSpace> s1(space), s2(space);
    set_pose(s1.get(), start);
    set_pose(s2.get(), b);
    const CurveValidator validator(si, *space, checker, kRadius, kStep, start, {9, 9, 0});
    return validator.checkMotion(s1.get(), s2.get());
  };
  ASSERT_EQ(cusps_of(*space, nudge, a).size(), 1U);
  EXPECT_FALSE(from_start(nudge, a));
  EXPECT_TRUE(from_start(manoeuvre, a));
}

}  // namespace
}  // namespace uneven::frontend::ompl_detail
