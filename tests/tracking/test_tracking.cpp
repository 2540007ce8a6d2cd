// Tracking: the simulator's physics against analytic values, the controller on feasible and
// infeasible references, determinism, and the trajectory CSV reader.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "tracking/tracking_fixtures.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/terrain/scene.hpp"
#include "uneven/tracking/reference.hpp"
#include "uneven/tracking/simulator.hpp"
#include "uneven/tracking/track.hpp"

namespace uneven {
namespace {

using test::drive;
using test::plane_points;
using tracking::Ground;

config::Config flat_config() {
  config::Config c;
  c.mapping.bounds = {-3, 3, -3, 3};
  return c;
}

TEST(Simulator, CoastingDownASlopeAcceleratesAtGSinPitchUntilTheSpeedLimit) {
  const double tilt = 0.2;
  config::Config c = flat_config();
  const Ground ground(plane_points(tilt), c.mapping);
  tracking::Simulator sim(ground.fitter(), config::tracking_options(c));
  // Heading -x is downhill on this plane; the contact reports the nose-down pitch.
  const tracking::Contact contact = sim.contact(0.5, 0.0, kPi);
  EXPECT_NEAR(contact.sin_vphi_x, -std::sin(tilt), 2e-3);
  tracking::VehicleState s;
  s.x = 0.5;
  s.yaw = kPi;
  const double dt = 0.01;
  for (int i = 0; i < 5; ++i) sim.step(s, {0.0, 0.0}, dt);  // motor off
  EXPECT_NEAR(s.v, 9.81 * std::sin(tilt) * 0.05, 1e-3);
  for (int i = 0; i < 100; ++i) sim.step(s, {0.0, 0.0}, dt);
  EXPECT_DOUBLE_EQ(s.v, c.limits.v_max_mps);  // the robot's own limit clamps
  EXPECT_LT(s.x, 0.5 - 0.3);                  // it rolled downhill
  // Uphill, coasting from the limit decelerates at the same rate.
  tracking::VehicleState up;
  up.x = -1.0;
  up.v = 0.5;
  for (int i = 0; i < 10; ++i) sim.step(up, {0.0, 0.0}, dt);
  EXPECT_NEAR(up.v, 0.5 - 9.81 * std::sin(tilt) * 0.1, 2e-3);
  // The motor's acceleration is clamped at a_lon before gravity acts.
  tracking::VehicleState push;
  push.x = -1.0;
  sim.step(push, {100.0, 0.0}, dt);
  EXPECT_NEAR(push.v, (c.limits.a_lon_mps2 - 9.81 * std::sin(tilt)) * dt, 1e-3);
}

TEST(Simulator, SteeringFollowsItsLagAndRateLimit) {
  config::Config c = flat_config();
  const Ground ground(plane_points(0.0), c.mapping);
  tracking::Simulator sim(ground.fitter(), config::tracking_options(c));
  tracking::VehicleState s;
  s.v = 0.3;
  sim.step(s, {0.0, 0.5}, 0.01);
  // Rate limit: 1.5 rad/s for 0.01 s (the lag alone would move 0.5 / 0.05 * 0.01 = 0.1 rad).
  EXPECT_NEAR(s.steer, 1.5 * 0.01, 1e-12);
  for (int i = 0; i < 200; ++i) sim.step(s, {0.0, 2.0}, 0.01);
  EXPECT_DOUBLE_EQ(s.steer, c.vehicle.max_steer_rad);
}

TEST(Tracking, FeasibleTrajectoryOnFlatGroundIsTrackedWithinACentimetre) {
  // A feasible S-curve at 0.4 m/s, |kappa| <= 1.2 < kappa_max = tan(0.5) / 0.26 = 2.1 1/m.
  // Bound: the steering lag (0.05 s) and speed loop (0.1 s) would leave errors of a few cm
  // uncorrected at this speed; feed-forward plus the MPC's feedback should leave < 1 cm mean
  // and < 3 cm max.
  config::Config c = flat_config();
  const Ground ground(plane_points(0.0), c.mapping);
  const auto poses = test::s_curve_poses();
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  const auto r = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  EXPECT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_LT(r.error_mean_m, 0.01);
  EXPECT_LT(r.error_max_m, 0.03);
  EXPECT_LE(r.cross_track_mean_m, r.error_mean_m + 1e-12);
  EXPECT_EQ(r.ticks, static_cast<int>(r.log.size()));
  EXPECT_NEAR(r.log.back().t, ref.duration() + c.tracking.settle_s, 0.011);
  EXPECT_EQ(r.unknown_contacts, 0);
  // (Speed against real time is a benchmark figure: summary.csv's realtime_factor_median.)
}

TEST(Tracking, TheAuthorsProtocolStartsHalfAWheelbaseBackAndMeasuresAgainstTheReferenceAhead) {
  config::Config c = flat_config();
  const Ground ground(plane_points(0.0), c.mapping);
  const auto poses = test::s_curve_poses();
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  const auto ours = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  c.tracking.protocol = config::TrackingProtocol::kAuthors;
  const auto authors = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  ASSERT_EQ(authors.status, PlanStatus::kOk) << authors.message;
  // The robot starts 0.13 m behind the reference's start, which is 0.02 s further on.
  const auto a0 = ref.at(0.02);
  EXPECT_NEAR(authors.log[0].x, poses[0].x - 0.13, 1e-9);
  EXPECT_NEAR(authors.log[0].ref_x, a0.x, 1e-12);
  EXPECT_NEAR(authors.log[0].error, std::hypot(poses[0].x - 0.13 - a0.x, poses[0].y - a0.y), 1e-9);
  EXPECT_GT(authors.error_mean_m, ours.error_mean_m);
  EXPECT_LT(authors.log.back().error, 0.01);  // the controller closes the start offset
}

TEST(Tracking, ReversingIsTrackedAsWellAsDrivingForward) {
  // The S-curve of the test above, driven backwards: the same positions with the heading turned
  // by pi, so the reference speed is -0.4 m/s and the steering mirrored.
  config::Config c = flat_config();
  const Ground ground(plane_points(0.0), c.mapping);
  auto poses = test::s_curve_poses();
  for (TimedPose& p : poses) p.yaw += kPi;
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  EXPECT_LT(ref.at(4.0).v, -0.3);
  const auto r = tracking::track(ref, ground, config::tracking_options(c), 1, true);
  EXPECT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_LT(r.error_mean_m, 0.01);
  EXPECT_LT(r.error_max_m, 0.03);
  for (const auto& row : r.log) {
    if (row.t > 0.5 && row.t < 7.5) {
      ASSERT_LT(row.v, 0.0) << row.t;  // the robot drives backwards
    }
  }
}

TEST(Tracking, TooFastReferenceDivergesAndCountsAtTheBound) {
  config::Config c = flat_config();
  c.tracking.divergence_m = 0.3;
  const Ground ground(plane_points(0.0), c.mapping);
  const auto poses = drive(
      1.0, 6.0, [](double) { return 0.0; }, -2.8, 0.0);  // twice v_max
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  const auto r = tracking::track(ref, ground, config::tracking_options(c), 1);
  EXPECT_EQ(r.status, PlanStatus::kTrackingDiverged);
  EXPECT_NE(r.message.find("exceeds tracking.divergence_m"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(r.error_max_m, 0.3);
  EXPECT_LT(r.ticks, static_cast<int>((ref.duration() + 1.0) / 0.01));
  EXPECT_GT(r.error_mean_m, 0.1);
}

TEST(Tracking, SameSeedSameNumbersDifferentSeedDifferentNoise) {
  config::Config c = flat_config();
  c.tracking.noise_position_m = 0.005;
  c.tracking.noise_steer_rad = 0.01;
  const Ground ground(plane_points(0.1), c.mapping);
  const auto poses = drive(0.4, 5.0, [](double t) { return 0.8 * std::cos(t); });
  const tracking::Reference ref(kinematics_from_poses(poses), c.vehicle.wheelbase_m,
                                c.vehicle.max_steer_rad);
  const auto a = tracking::track(ref, ground, config::tracking_options(c), 7),
             b = tracking::track(ref, ground, config::tracking_options(c), 7),
             d = tracking::track(ref, ground, config::tracking_options(c), 8);
  EXPECT_EQ(a.error_mean_m, b.error_mean_m);
  EXPECT_EQ(a.error_max_m, b.error_max_m);
  EXPECT_EQ(a.final_position_error_m, b.final_position_error_m);
  EXPECT_NE(a.error_mean_m, d.error_mean_m);
}

TEST(Kinematics, FiniteDifferencesOfACircleGiveItsSpeedAndYawRate) {
  std::vector<TimedPose> poses;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i, th = 0.5 * t;  // radius 0.8 at 0.4 m/s
    poses.push_back({t, 0.8 * std::sin(th), 0.8 * (1 - std::cos(th)), th});
  }
  const auto k = kinematics_from_poses(poses);
  for (std::size_t i = 1; i + 1 < k.size(); ++i) {
    EXPECT_NEAR(std::hypot(k[i].vx, k[i].vy), 0.4, 1e-4);
    EXPECT_NEAR(k[i].yaw_rate, 0.5, 1e-9);
    // Centripetal v^2 / r, where both differences are central (not next to the ends).
    if (i >= 2 && i + 2 < k.size()) {
      EXPECT_NEAR(std::hypot(k[i].ax, k[i].ay), 0.4 * 0.5, 1e-4);
    }
  }
  const tracking::Reference ref(k, 0.26, 0.5);
  EXPECT_NEAR(ref.at(1.0).steer, std::atan(0.26 / 0.8), 1e-3);
  EXPECT_NEAR(ref.at(1.0).v, 0.4, 1e-4);
  EXPECT_EQ(ref.at(5.0).v, 0.0);  // at rest after the end
}

TEST(TrajectoryCsv, BadInputIsRejectedWithFileLineAndColumn) {
  auto error_of = [](const std::string& text) {
    try {
      tracking::parse_trajectory_csv(text, "traj.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(""), "traj.csv: empty file (expected a header with at least t,x,y,yaw)");
  EXPECT_EQ(error_of("t,x,y\n0,0,0\n"),
            "traj.csv:1: missing column 'yaw' (expected a header with at least t,x,y,yaw)");
  EXPECT_EQ(error_of("t,x,y,yaw\n0,0,0,0\n0,1,0,0\n"),
            "traj.csv:3: column 't': times must increase strictly (0 after 0)");
  EXPECT_EQ(error_of("t,x,y,yaw\n0,0,0,0\n0.1,nan,0,0\n"),
            "traj.csv:3: column 'x': expected a finite number, got 'nan'");
  EXPECT_EQ(error_of("t,x,y,yaw\n0,0,0,0\n"),
            "traj.csv: 1 trajectory rows; at least two are needed");
  EXPECT_EQ(error_of("t,x,y,yaw\n0,0,0\n"), "traj.csv:2: expected 4 fields, got 3");
  // Extra columns and any order are fine (the format `uneven plan` writes).
  const auto p =
      tracking::parse_trajectory_csv("yaw,t,y,x,v\n0.5,0,2,1,9\n0.6,0.1,2.1,1.1,9\n", "t.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].x, 1.1);
  EXPECT_EQ(p[1].yaw, 0.6);
}

}  // namespace
}  // namespace uneven
