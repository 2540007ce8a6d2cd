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
  const InitialGuess guess = frontend::make_initial_guess(test::straight_path({-1.5, 0.0}, {1.5, 0.0}), cfg.backend);
  const BackendResult r = optimize(guess, map, cfg);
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
    const double v1 = r.trajectory.xy.eval(f * T, 1).norm(), v2 = r.trajectory.xy.eval((1 - f) * T, 1).norm();
    EXPECT_NEAR(v1, v2, 0.01) << f;
  }
  // Ends where asked.
  EXPECT_LT((r.trajectory.xy.eval(T, 0) - Eigen::Vector2d(1.5, 0.0)).norm(), 1e-6);
}

TEST(Optimizer, FullModelRespectsBodyFrameLimitsOnASlopeWhereFlatDoesNot) {
  // Driving up a 20 degree slope: the body-frame speed is |v| / cos(pitch) and gravity adds
  // g sin(pitch) = 3.4 m/s^2 to the longitudinal acceleration. With a_lon = 4 m/s^2, a flat model
  // accelerates too hard and drives too fast along the slope.
  const mapping::TerrainMap map = test::plane_map(0.35, 2.0);
  config::Config cfg = test_config();
  cfg.limits.a_lon_mps2 = 4.0;
  const InitialGuess guess = frontend::make_initial_guess(test::straight_path({-1.5, 0.1}, {1.5, 0.1}), cfg.backend);
  const BackendResult full = optimize(guess, map, cfg);
  ASSERT_EQ(full.status, PlanStatus::kOk) << full.message;
  EXPECT_LE(full.assessment.viol_speed, 0.02);
  EXPECT_LE(full.assessment.viol_lon, 0.02);
  cfg.backend.terrain_model = config::TerrainModel::kFlat;
  const BackendResult flat = optimize(guess, map, cfg);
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
  const InitialGuess guess = frontend::make_initial_guess(test::straight_path({-1.5, 0.0}, {1.5, 0.0}), cfg.backend);
  const BackendResult r = optimize(guess, map, cfg);
  EXPECT_NE(r.status, PlanStatus::kOk);
  EXPECT_TRUE(r.status == PlanStatus::kInfeasible || r.status == PlanStatus::kNotConverged) << r.message;
  EXPECT_GT(r.assessment.viol_lon, 0.02);
  EXPECT_FALSE(r.message.empty());
}

TEST(Optimizer, AuglagDriverAlsoSolvesTheFlatCase) {
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  config::Config cfg = test_config();
  cfg.backend.driver = config::BackendDriver::kAuglag;
  const InitialGuess guess = frontend::make_initial_guess(test::straight_path({-1.0, 0.0}, {1.0, 0.2}), cfg.backend);
  const BackendResult r = optimize(guess, map, cfg);
  ASSERT_TRUE(r.has_trajectory) << r.message;
  EXPECT_LE(r.assessment.max_rel_violation(), 0.02) << r.message;
}

}  // namespace
}  // namespace uneven::backend
