#include <gtest/gtest.h>

#include "backend_fixtures.hpp"
#include "test_support.hpp"
#include "uneven/backend/optimizer.hpp"

namespace uneven::backend {
namespace {

/// The configuration of these tests: iteration budgets decide, the clock never does (sanitizer
/// builds run several times slower).
config::Config test_config() {
  config::Config c;
  c.backend.time_limit_s = 300.0;
  return c;
}

TEST(Optimizer, StraightFlatCaseHasASymmetricSpeedProfile) {
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  config::Config cfg = test_config();
  const InitialGuess guess =
      frontend::make_initial_guess(test::straight_path({-1.5, 0.0}, {1.5, 0.0}), cfg.backend);
  const BackendResult r = optimize(guess, map, config::back_end_options(cfg));
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  const auto& a = r.assessment;
  EXPECT_LE(a.max_rel_violation(), 0.02);
  // No turning: the optimum is exactly straight, so any curvature is where the solver stopped
  // (side slip within 1e-3 m/s). 0.01 1/m is a 100 m radius, 1.5 % of the benchmark's mean |kappa|.
  EXPECT_LT(a.kappa_max, 0.01);
  EXPECT_LT(a.nonholonomic_max_mps, 5e-3);
  EXPECT_NEAR(a.max_vx, cfg.limits.v_max_mps, 0.02);  // time weight drives it to the limit
  // Symmetric in time: speed at t equals speed at T - t.
  const double T = r.trajectory.duration();
  for (double f : {0.05, 0.2, 0.35}) {
    const double v1 = r.trajectory.xy.eval(f * T, 1).norm(),
                 v2 = r.trajectory.xy.eval((1 - f) * T, 1).norm();
    EXPECT_NEAR(v1, v2, 0.01) << f;
  }
  // Ends where asked.
  EXPECT_LT((r.trajectory.xy.eval(T, 0) - Eigen::Vector2d(1.5, 0.0)).norm(), 1e-6);
}

TEST(Optimizer, StraightStretchesOfAFewCentimetresConverge) {
  // Front ends leave such stretches between cusps. Their penalty's curvature is ~1e7 against a
  // gradient of ~1e2, so L-BFGS's first trial step (its inverse Hessian starts as the identity)
  // lands metres away and NLopt's line search gives up; without the retry sized to the curvature
  // every outer iteration failed so, and these ended `infeasible` at the initial guess.
  const config::Config cfg = test_config();
  for (double alpha : {0.0, 0.35}) {
    const mapping::TerrainMap map = test::plane_map(alpha, 1.0);
    for (double length : {0.03, 0.05, 0.1}) {
      const BackendResult r = optimize(
          frontend::make_initial_guess(test::straight_path({0.0, 0.0}, {length, 0.0}), cfg.backend),
          map, config::back_end_options(cfg));
      EXPECT_EQ(r.status, PlanStatus::kOk)
          << length << " m on slope " << alpha << ": " << r.message;
      EXPECT_LE(r.assessment.max_rel_violation(), 0.02);
      EXPECT_GE(r.line_search_retries, 1) << "the case no longer needs the retry: make it harder";
    }
  }
}

/// A straight path from a to b driven in reverse: the heading points from b to a.
Path reverse_path(Eigen::Vector2d a, Eigen::Vector2d b) {
  Path p = test::straight_path(a, b);
  for (Pose2& q : p) q.yaw = wrap_angle(q.yaw + kPi);
  return p;
}

TEST(Optimizer, ReversingStraightIsTheMirrorOfDrivingForward) {
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  const config::Config cfg = test_config();
  const auto guesses = frontend::make_initial_guesses(reverse_path({-1.5, 0.0}, {1.5, 0.0}),
                                                      cfg.backend, cfg.limits);
  ASSERT_EQ(guesses.size(), 1u);
  EXPECT_EQ(guesses[0].direction, -1);
  const BackendResult r = optimize(guesses, map, config::back_end_options(cfg));
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_LE(r.assessment.max_rel_violation(), 0.02);
  EXPECT_NEAR(r.assessment.max_vx, cfg.limits.v_max_mps, 0.02);
  EXPECT_LT(r.assessment.kappa_max, 0.01);
  // The body-frame speed is negative all the way, symmetric in time.
  const auto dense = dense_samples(r.trajectory, map);
  for (std::size_t i = 1; i + 1 < dense.size(); ++i) ASSERT_LT(dense[i].vx, 0.0) << dense[i].t;
  const double T = r.trajectory.duration();
  for (double f : {0.05, 0.2, 0.35})
    EXPECT_NEAR(r.trajectory.xy.eval(f * T, 1).norm(), r.trajectory.xy.eval((1 - f) * T, 1).norm(),
                0.01);
  // Forward over the same line takes about the same time (the problem is direction-agnostic;
  // both solves stop at the residual tolerance, not at the exact optimum: 2.2 % apart measured).
  const BackendResult fwd = optimize(
      frontend::make_initial_guess(test::straight_path({-1.5, 0.0}, {1.5, 0.0}), cfg.backend), map,
      config::back_end_options(cfg));
  ASSERT_EQ(fwd.status, PlanStatus::kOk) << fwd.message;
  EXPECT_NEAR(T, fwd.trajectory.duration(), 0.05 * T);
}

TEST(Optimizer, CuspStopsAndJoinsTheSegmentsContinuously) {
  // Forward from x = -1.5 to 0.5 (heading 0), then reverse to x = -0.5 with the same heading.
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  const config::Config cfg = test_config();
  Path path = test::straight_path({-1.5, 0.0}, {0.5, 0.0});
  const Path back = reverse_path({0.5, 0.0}, {-0.5, 0.0});
  path.insert(path.end(), back.begin() + 1, back.end());
  const auto guesses = frontend::make_initial_guesses(path, cfg.backend, cfg.limits);
  ASSERT_EQ(guesses.size(), 2u);
  const BackendResult r = optimize(guesses, map, config::back_end_options(cfg));
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_LE(r.assessment.max_rel_violation(), 0.02);
  EXPECT_NE(r.message.find("2 segments (1 reverse"), std::string::npos) << r.message;
  const auto& xy = r.trajectory.xy;
  EXPECT_EQ(xy.pieces(), guesses[0].xy_pieces() + guesses[1].xy_pieces());
  EXPECT_EQ(r.trajectory.yaw.pieces(), guesses[0].yaw_pieces() + guesses[1].yaw_pieces());
  // The join: at rest at x = 0.5, position and velocity continuous.
  double t_cusp = 0.0;
  for (int i = 0; i < guesses[0].xy_pieces(); ++i) t_cusp += xy.durations[i];
  EXPECT_NEAR(xy.eval(t_cusp, 0).x(), 0.5, 1e-6);
  EXPECT_LT(xy.eval(t_cusp - 1e-9, 1).norm(), 1e-6);
  EXPECT_LT(xy.eval(t_cusp + 1e-9, 1).norm(), 1e-6);
  EXPECT_NEAR(r.trajectory.yaw.eval(t_cusp - 1e-9, 0)[0],
              r.trajectory.yaw.eval(t_cusp + 1e-9, 0)[0], 1e-6);
  // Forward before the cusp, reverse after it; ends at x = -0.5.
  const auto dense = dense_samples(r.trajectory, map);
  for (const auto& d : dense) {
    if (d.t > 0.05 && d.t < t_cusp - 0.05) {
      ASSERT_GT(d.vx, 0.0) << d.t;
    }
    if (d.t > t_cusp + 0.05 && d.t < r.trajectory.duration() - 0.05) {
      ASSERT_LT(d.vx, 0.0) << d.t;
    }
  }
  EXPECT_NEAR(xy.eval(r.trajectory.duration(), 0).x(), -0.5, 1e-6);
  EXPECT_NEAR(r.total_time_s, r.trajectory.duration(), 1e-9);
}

TEST(Optimizer, FullModelRespectsBodyFrameLimitsOnASlopeWhereFlatDoesNot) {
  // Driving up a 20 degree slope: the body-frame speed is |v| / cos(pitch) and gravity adds
  // g sin(pitch) = 3.4 m/s^2 to the longitudinal acceleration. With a_lon = 4 m/s^2, a flat model
  // accelerates too hard and drives too fast along the slope.
  const mapping::TerrainMap map = test::plane_map(0.35, 2.0);
  config::Config cfg = test_config();
  cfg.limits.a_lon_mps2 = 4.0;
  const InitialGuess guess =
      frontend::make_initial_guess(test::straight_path({-1.5, 0.1}, {1.5, 0.1}), cfg.backend);
  const BackendResult full = optimize(guess, map, config::back_end_options(cfg));
  ASSERT_EQ(full.status, PlanStatus::kOk) << full.message;
  EXPECT_LE(full.assessment.viol_speed, 0.02);
  EXPECT_LE(full.assessment.viol_lon, 0.02);
  cfg.backend.terrain_model = config::TerrainModel::kFlat;
  const BackendResult flat = optimize(guess, map, config::back_end_options(cfg));
  ASSERT_TRUE(flat.has_trajectory) << flat.message;
  // Judged by the terrain (assess always uses the full model), the flat plan exceeds the limits.
  EXPECT_GT(flat.assessment.viol_speed, 0.03);
  EXPECT_GT(flat.assessment.max_rel_violation(), 0.03);
  EXPECT_EQ(flat.status, PlanStatus::kInfeasible) << flat.message;
}

TEST(Optimizer, LimitsThatCannotBeMetGiveAStatus) {
  // Gravity along a 20 degree slope alone is 3.4 m/s^2, above an a_lon limit of 2 m/s^2: no
  // trajectory can stand on it, let alone climb.
  const mapping::TerrainMap map = test::plane_map(0.35, 2.0);
  config::Config cfg = test_config();
  cfg.limits.a_lon_mps2 = 2.0;
  cfg.backend.max_outer_iterations = 4;
  const InitialGuess guess =
      frontend::make_initial_guess(test::straight_path({-1.5, 0.0}, {1.5, 0.0}), cfg.backend);
  const BackendResult r = optimize(guess, map, config::back_end_options(cfg));
  EXPECT_NE(r.status, PlanStatus::kOk);
  EXPECT_TRUE(r.status == PlanStatus::kInfeasible || r.status == PlanStatus::kNotConverged)
      << r.message;
  EXPECT_GT(r.assessment.viol_lon, 0.02);
  EXPECT_FALSE(r.message.empty());
}

TEST(Optimizer, AuglagDriverAlsoSolvesTheFlatCase) {
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  config::Config cfg = test_config();
  cfg.backend.driver = config::BackendDriver::kAuglag;
  const InitialGuess guess =
      frontend::make_initial_guess(test::straight_path({-1.0, 0.0}, {1.0, 0.2}), cfg.backend);
  const BackendResult r = optimize(guess, map, config::back_end_options(cfg));
  ASSERT_TRUE(r.has_trajectory) << r.message;
  EXPECT_LE(r.assessment.max_rel_violation(), 0.02) << r.message;
}

TEST(Optimizer, AuglagAndPhrBothConvergeOnHillsToTrajectoriesOfAlmostTheSameDuration) {
  // NLopt's AUGLAG on the per-piece aggregates and our PHR on every sample: both within
  // tolerance, both lower the objective from the guess, and they end at nearly the same optimum.
  const mapping::TerrainMap map = test::hills_map();
  BackendResult r[2];
  for (int d = 0; d < 2; ++d) {
    config::Config cfg = test_config();
    cfg.backend.driver = d == 0 ? config::BackendDriver::kPhr : config::BackendDriver::kAuglag;
    const InitialGuess guess = frontend::make_initial_guess(test::s_path(), cfg.backend);
    r[d] = optimize(guess, map, config::back_end_options(cfg));
    ASSERT_EQ(r[d].status, PlanStatus::kOk) << "driver " << d << ": " << r[d].message;
    EXPECT_LT(r[d].residual, cfg.backend.constraint_tolerance);
    EXPECT_LE(r[d].assessment.max_rel_violation(), 0.02);
    EXPECT_LT(r[d].cost_final, r[d].cost_initial) << "driver " << d;
  }
  EXPECT_NEAR(r[1].total_time_s, r[0].total_time_s, 0.05 * r[0].total_time_s);
  EXPECT_GE(r[1].outer_iterations, 1);  // counted from AUGLAG's value-only evaluations
}

}  // namespace
}  // namespace uneven::backend
