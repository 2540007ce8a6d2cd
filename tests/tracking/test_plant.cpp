// The bullet plant's physics against analytic values (free rolling, braking, friction on side
// slopes, a circle's yaw rate), its agreement with the kinematic plant on a plane, its
// convergence in the physics rate, and its determinism; the heightfield built from the cloud.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"
#include "tracking/bullet_plant.hpp"
#include "tracking/tracking_fixtures.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/terrain/scene.hpp"
#include "uneven/tracking/plant.hpp"
#include "uneven/tracking/track.hpp"

namespace uneven {
namespace {

using test::plane_points;
using tracking::Ground;
using tracking::MotorCommand;
using tracking::PlantArea;

config::Config bullet_config(double hz, double half_size = 3.0) {
  config::Config c;
  c.mapping.bounds = {-half_size, half_size, -half_size, half_size};
  c.tracking.plant = config::PlantKind::kBullet;
  c.tracking.physics_hz = hz;
  return c;
}

PlantArea area_of(double half) { return {-half + 0.1, half - 0.1, -half + 0.1, half - 0.1}; }

/// Runs `plant` for `seconds` under a fixed command, in control periods of 0.01 s.
void run(tracking::Plant& plant, const MotorCommand& u, double seconds) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.01)); ++i) plant.step(u, 0.01);
}

class BulletPhysics : public ::testing::TestWithParam<double> {};

TEST_P(BulletPhysics, FreeRollingDownASlopeAcceleratesAtGSinTheta) {
  const double tilt = 0.2;
  const config::Config c = bullet_config(GetParam());
  const Ground ground(plane_points(tilt), c.mapping);
  auto plant = tracking::make_plant(ground, config::tracking_options(c), area_of(3.0));
  plant->reset(1.5, 0.0, kPi, 0.0, 0.0);  // heading -x: downhill
  run(*plant, {}, 0.3);                   // the suspension settles
  const double v0 = plant->measure().v;
  run(*plant, {}, 0.6);
  const double v1 = plant->measure().v;
  const double a = (v1 - v0) / 0.6, expected = 9.81 * std::sin(tilt);
  EXPECT_NEAR(a, expected, 0.02 * expected) << "measured " << a;
}

TEST_P(BulletPhysics, BrakedOnASlopeItHolds) {
  const config::Config c = bullet_config(GetParam());
  const Ground ground(plane_points(0.3), c.mapping);  // tan 0.3 = 0.31 < mu 1
  auto plant = tracking::make_plant(ground, config::tracking_options(c), area_of(3.0));
  plant->reset(0.0, 0.0, kPi, 0.0, 0.0);
  MotorCommand brake;
  brake.brake = true;
  run(*plant, brake, 0.5);
  const auto p0 = plant->measure();
  run(*plant, brake, 5.0);
  const auto p1 = plant->measure();
  EXPECT_LT(std::hypot(p1.x - p0.x, p1.y - p0.y), 0.002);
}

TEST_P(BulletPhysics, OnASideSlopeItStaysBelowTheFrictionAngleAndSlidesAbove) {
  for (const double tan_theta : {0.45, 0.55}) {
    config::Config c = bullet_config(GetParam(), 7.0);
    c.tracking.friction_mu = 0.5;
    const Ground ground(plane_points(std::atan(tan_theta), 14.0), c.mapping);
    auto plant = tracking::make_plant(ground, config::tracking_options(c), area_of(7.0));
    plant->reset(5.0, 0.0, 0.5 * kPi, 0.0, 0.0);  // heading +y: the slope falls to its right
    run(*plant, {}, 0.5);
    const auto p0 = plant->measure();
    run(*plant, {}, 5.0);
    const auto p1 = plant->measure();
    const double moved = std::hypot(p1.x - p0.x, p1.y - p0.y);
    if (tan_theta < 0.5) {
      EXPECT_LT(moved, 0.002) << "tan theta " << tan_theta;
    } else {
      EXPECT_GT(moved, 0.5) << "tan theta " << tan_theta;
      EXPECT_LT(p1.x, p0.x);  // downhill
    }
  }
}

TEST_P(BulletPhysics, ASlowCircleOnFlatGroundTurnsAtTheKinematicYawRate) {
  const config::Config c = bullet_config(GetParam());
  const Ground ground(plane_points(0.0), c.mapping);
  auto plant = tracking::make_plant(ground, config::tracking_options(c), area_of(3.0));
  const double steer = 0.3, v_set = 0.2;
  plant->reset(0.0, -1.0, 0.0, v_set, steer);
  auto drive_for = [&](double seconds, double* expected_turn) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.01)); ++i) {
      const auto m = plant->measure();
      if (expected_turn) *expected_turn += m.v * std::tan(m.steer) / c.vehicle.wheelbase_m * 0.01;
      MotorCommand u;
      u.accel = 10.0 * (v_set - m.v);
      u.steer_setpoint = steer;
      plant->step(u, 0.01);
    }
  };
  drive_for(2.0, nullptr);
  const double yaw0 = plant->measure().yaw;
  double expected = 0.0;
  drive_for(4.0, &expected);
  const double turned = plant->measure().yaw - yaw0;
  EXPECT_NEAR(turned, expected, 0.01 * expected) << "turned " << turned;
  EXPECT_NEAR(plant->measure().v, v_set, 0.01);
}

INSTANTIATE_TEST_SUITE_P(At100And500Hz, BulletPhysics, ::testing::Values(100.0, 500.0),
                         [](const ::testing::TestParamInfo<double>& p) {
                           return std::to_string(static_cast<int>(p.param)) + "Hz";
                         });

tracking::Reference s_curve(const config::Config& c) {
  return tracking::Reference(kinematics_from_poses(test::s_curve_poses()), c.vehicle.wheelbase_m,
                             c.vehicle.max_steer_rad);
}

TEST(BulletTracking, OnAPlaneTheBulletAndKinematicPlantsAgreeWithinMillimetres) {
  config::Config c = bullet_config(200.0);
  const Ground ground(plane_points(0.0), c.mapping);
  const auto ref = s_curve(c);
  const auto bullet = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  c.tracking.plant = config::PlantKind::kKinematic;
  const auto kinematic = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  ASSERT_EQ(bullet.status, PlanStatus::kOk) << bullet.message;
  ASSERT_EQ(kinematic.status, PlanStatus::kOk) << kinematic.message;
  ASSERT_EQ(bullet.log.size(), kinematic.log.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < bullet.log.size(); ++i)
    gap = std::max(gap, std::hypot(bullet.log[i].x - kinematic.log[i].x,
                                   bullet.log[i].y - kinematic.log[i].y));
  EXPECT_LT(gap, 0.005);
  EXPECT_NEAR(bullet.error_mean_m, kinematic.error_mean_m, 0.003);
  EXPECT_GT(bullet.physics_steps, 0);
  EXPECT_EQ(bullet.wheel_steps_airborne, 0);
}

TEST(BulletTracking, ErrorsAt200And500HzAgreeWithinFivePercentOnHills) {
  config::Config c = bullet_config(200.0, 5.0);
  terrain::SceneOptions so;
  so.size_m = 10.0;
  so.density = 900.0;
  const Ground ground(terrain::generate_scene(so).points, c.mapping);
  const auto ref = s_curve(c);
  const auto at200 = tracking::track(ref, ground, config::tracking_options(c), 1);
  c.tracking.physics_hz = 500.0;
  const auto at500 = tracking::track(ref, ground, config::tracking_options(c), 1);
  ASSERT_EQ(at200.status, PlanStatus::kOk) << at200.message;
  ASSERT_EQ(at500.status, PlanStatus::kOk) << at500.message;
  EXPECT_NEAR(at200.error_mean_m, at500.error_mean_m, 0.05 * at500.error_mean_m)
      << at200.error_mean_m << " vs " << at500.error_mean_m;
}

TEST(BulletTracking, TheSameRunGivesTheSameNumbers) {
  const config::Config c = bullet_config(200.0);
  const Ground ground(plane_points(0.1), c.mapping);
  const auto ref = s_curve(c);
  const auto a = tracking::track(ref, ground, config::tracking_options(c), 3, true),
             b = tracking::track(ref, ground, config::tracking_options(c), 3, true);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    ASSERT_EQ(a.log[i].x, b.log[i].x) << i;
    ASSERT_EQ(a.log[i].y, b.log[i].y) << i;
  }
  EXPECT_EQ(a.error_mean_m, b.error_mean_m);
}

TEST(HeightGrid, IsExactOnAPlaneFillsGapsAndWallsThemOffWhenUnknownIsOccupied) {
  const double tilt = 0.25;
  std::vector<Point3> points = plane_points(tilt);
  // A hole: no points in [0.5, 1.0] x [0.5, 1.0].
  points.erase(std::remove_if(points.begin(), points.end(),
                              [](const Point3& p) {
                                return p.x > 0.5 && p.x < 1.0 && p.y > 0.5 && p.y < 1.0;
                              }),
               points.end());
  const mapping::PointIndex index(points, 0.1);
  const PlantArea area{-2.0, 2.0, -2.0, 2.0};
  const auto free_grid =
      tracking::build_height_grid(index, area, 0.05, 0.2, config::UnknownPolicy::kFree);
  EXPECT_EQ(free_grid.nx, 81);
  EXPECT_GT(free_grid.unknown_nodes, 0);
  double worst = 0.0;
  for (double x = -1.9; x < 1.9; x += 0.137)
    for (double y = -1.9; y < 1.9; y += 0.113)
      if (!(x > 0.45 && x < 1.05 && y > 0.45 && y < 1.05))
        worst = std::max(worst, std::abs(free_grid.height(x, y) - std::tan(tilt) * x));
  EXPECT_LT(worst, 1e-6);
  // Inside the hole the neighbours' mean continues the ground within a few millimetres.
  EXPECT_NEAR(free_grid.height(0.75, 0.75), std::tan(tilt) * 0.75, 0.02);
  const auto walled =
      tracking::build_height_grid(index, area, 0.05, 0.2, config::UnknownPolicy::kOccupied);
  EXPECT_NEAR(walled.height(0.75, 0.75) - free_grid.height(0.75, 0.75),
              tracking::kUnknownWallHeight, 1e-9);
  EXPECT_EQ(walled.height(-1.0, -1.0), free_grid.height(-1.0, -1.0));
  // Within the scan radius of the hole's edge a gap is bridged, not walled.
  EXPECT_EQ(walled.height(0.55, 0.75), free_grid.height(0.55, 0.75));
  EXPECT_GT(walled.unscanned_nodes, 0);
  EXPECT_LT(walled.unscanned_nodes, walled.unknown_nodes);
}

}  // namespace
}  // namespace uneven
