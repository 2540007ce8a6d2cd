// Both plants hold the robot's limits, so that tracking error measures what the paper says it
// measures: a plan that asks for more speed, steering angle or steering rate than the robot has
// falls behind by what the limit predicts (issue 31).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"
#include "tracking/tracking_fixtures.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/tracking/plant.hpp"
#include "uneven/tracking/reference.hpp"
#include "uneven/tracking/track.hpp"

namespace uneven {
namespace {

using test::plane_points;
using tracking::Ground;
using tracking::MotorCommand;

class RobotLimits : public ::testing::TestWithParam<config::PlantKind> {
 protected:
  config::Config config() const {
    config::Config c;
    c.mapping.bounds = {-3.5, 3.5, -3.5, 3.5};
    c.tracking.plant = GetParam();
    return c;
  }
};

TEST_P(RobotLimits, AReferenceTwentyPerCentFasterThanVMaxFallsBehindByTheDifference) {
  config::Config c = config();
  c.tracking.divergence_m = 5.0;
  const Ground ground(plane_points(0.0, 7.0), c.mapping);
  // A straight line at 1.2 v_max from the first sample on: 0.6 m/s for 8 s.
  const double v_ref = 1.2 * c.limits.v_max_mps, duration = 8.0;
  std::vector<TimedPose> poses;
  for (int i = 0; i <= 800; ++i) poses.push_back({i * 0.01, -3.0 + v_ref * i * 0.01, 0.0, 0.0});
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  const auto r = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  // The robot cannot go faster than v_max: at the end it is (v_ref - v_max) T behind.
  const double predicted = (v_ref - c.limits.v_max_mps) * duration;
  double behind = 0.0;
  for (const auto& s : r.log)
    if (std::abs(s.t - duration) < 0.005) behind = s.error;
  EXPECT_NEAR(behind, predicted, 0.05 * predicted) << "behind " << behind;
  double v_max_seen = 0.0;
  for (const auto& s : r.log) v_max_seen = std::max(v_max_seen, s.v);
  // The kinematic plant clamps the speed; the bullet plant's motor stops driving at v_max,
  // decided per control period behind tracking.latency_s, so the chassis overshoots by what one
  // period of full acceleration adds before the cut reaches it (2.4 % measured).
  const double slack = GetParam() == config::PlantKind::kKinematic ? 1e-9 : 0.03;
  EXPECT_LE(v_max_seen, c.limits.v_max_mps * (1.0 + slack));
}

/// Drives at `v` with a constant steering set-point for `seconds`; returns the heading change.
double turn(tracking::Plant& plant, double v, double setpoint, double seconds, double* max_steer) {
  const double yaw0 = plant.measure().yaw;
  for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.01)); ++i) {
    const auto m = plant.measure();
    *max_steer = std::max(*max_steer, std::abs(m.steer));
    MotorCommand u;
    u.accel = 10.0 * (v - m.v);
    u.steer_setpoint = setpoint;
    plant.step(u, 0.01);
  }
  return plant.measure().yaw - yaw0;
}

TEST_P(RobotLimits, ASteeringSetPointTwentyPerCentBeyondTheLimitTurnsAtTheLimit) {
  const config::Config c = config();
  const Ground ground(plane_points(0.0, 7.0), c.mapping);
  auto plant = tracking::make_plant(ground, config::tracking_options(c), {-3.3, 3.3, -3.3, 3.3});
  const double v = 0.2, max = c.vehicle.max_steer_rad;
  plant->reset(0.0, -1.2, 0.0, v, max);
  double seen = 0.0;
  turn(*plant, v, 1.2 * max, 1.0, &seen);  // settle on the circle
  const double turned = turn(*plant, v, 1.2 * max, 4.0, &seen);
  // The circle of the limit, v tan(delta_max) / L, not of the set-point (28 % tighter).
  const double at_limit = v * std::tan(max) / c.vehicle.wheelbase_m * 4.0;
  const double at_setpoint = v * std::tan(1.2 * max) / c.vehicle.wheelbase_m * 4.0;
  EXPECT_NEAR(turned, at_limit, 0.03 * at_limit) << "turned " << turned;
  EXPECT_LT(turned, at_limit + 0.5 * (at_setpoint - at_limit));
  EXPECT_LE(seen, max + 1e-9);
}

TEST_P(RobotLimits, SteeringMovesNoFasterThanItsRateLimit) {
  const config::Config c = config();
  const Ground ground(plane_points(0.0, 7.0), c.mapping);
  auto plant = tracking::make_plant(ground, config::tracking_options(c), {-3.3, 3.3, -3.3, 3.3});
  plant->reset(0.0, 0.0, 0.0, 0.2, 0.0);
  const double rate = c.vehicle.max_steer_rate_radps, max = c.vehicle.max_steer_rad;
  // A set-point step to the limit: steering needs max / rate = 0.33 s, whatever is asked.
  double reached_at = -1.0, previous = 0.0, fastest = 0.0;
  for (int i = 1; i <= 100; ++i) {
    MotorCommand u;
    u.accel = 10.0 * (0.2 - plant->measure().v);
    u.steer_setpoint = 1.2 * max;
    plant->step(u, 0.01);
    const double s = plant->measure().steer;
    fastest = std::max(fastest, (s - previous) / 0.01);
    previous = s;
    if (reached_at < 0.0 && s >= 0.99 * max) reached_at = i * 0.01;
  }
  EXPECT_LE(fastest, rate * (1.0 + 1e-9));
  ASSERT_GT(reached_at, 0.0);
  EXPECT_GE(reached_at, 0.99 * max / rate - 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothPlants, RobotLimits,
                         ::testing::Values(config::PlantKind::kKinematic,
                                           config::PlantKind::kBullet),
                         [](const ::testing::TestParamInfo<config::PlantKind>& p) {
                           return std::string(p.param == config::PlantKind::kKinematic ? "Kinematic"
                                                                                       : "Bullet");
                         });

}  // namespace
}  // namespace uneven
