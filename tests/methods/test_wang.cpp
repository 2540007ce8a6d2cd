// The stages of the method `wang` against facts known without the code: the penalty MINCO's
// gradient against finite differences and its velocity penalty below v_max, the surface A* on a
// terrain with one passage, the travel cost of analytic surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"
#include "uneven/backend/penalty_minco.hpp"
#include "uneven/frontend/surface_astar.hpp"
#include "uneven/mapping/surface.hpp"
#include "uneven/methods/method.hpp"

namespace uneven {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A 6 x 6 m surface at 0.1 m: a bowl of heights with a wall (no ground) in a square, so that
/// obstacle distances, costs and the field are all non-trivial.
mapping::SurfaceGrid bumpy_surface(const mapping::SurfaceOptions& o) {
  const int n = 60;
  std::vector<double> h(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * 0.1, y = (j + 0.5) * 0.1;
      double z = 0.05 * (x - 3) * (x - 3) + 0.3 * std::sin(2.0 * y);
      if (i >= 28 && i <= 33 && j >= 40 && j <= 45) z = kNaN;
      // A sharp ridge: a kink whose second difference exceeds the travel cost's floor.
      if (j == 15) z += 12.0;
      h[static_cast<std::size_t>(i * n + j)] = z;
    }
  return mapping::SurfaceGrid(0.0, 0.0, n, n, h, o);
}

TEST(SurfaceGrid, TravelCostOfAPlaneIsZeroAndAKinkIsCosted) {
  mapping::SurfaceOptions o;
  const mapping::SurfaceGrid s = bumpy_surface(o);
  // On smooth ground the second differences are millimetres: below the floor.
  EXPECT_EQ(s.cost(10, 30), 0.0);
  // On the ridge the second difference along y is 24 m, beside it 12 m: costs of 40 (24 - 0.4)
  // and 40 (12 - 0.4), both clamped at 400.
  EXPECT_DOUBLE_EQ(s.cost(10, 15), 400.0);
  EXPECT_DOUBLE_EQ(s.cost(10, 16), 400.0);
  EXPECT_EQ(s.cost(10, 17), 0.0);
  // The field decays linearly: 0.9 m from the nearest costed cell, 400 (2.5 - 0.9) / 2.5.
  EXPECT_NEAR(s.field(10, 25), 256.0, 1e-9);
  EXPECT_EQ(s.field(10, 45), 0.0);  // 2.9 m away: beyond R
  // The ridge is a wall seen from its sides (12 m is 60 voxels).
  EXPECT_TRUE(s.obstacle(10, 15));
  EXPECT_FALSE(s.obstacle(10, 16));
  // The missing square is an obstacle; 0.5 m beside it the distance is 0.5 m.
  EXPECT_TRUE(s.obstacle(30, 42));
  EXPECT_NEAR(s.distance(30, 37), 0.3, 1e-9);
  EXPECT_NEAR(s.distance(5, 25), 1.0, 1e-9);           // 1 m from the ridge
  EXPECT_DOUBLE_EQ(s.distance(5, 32), o.clearance_m);  // 1.7 m: capped
}

TEST(PenaltyMinco, GradientMatchesFiniteDifferences) {
  mapping::SurfaceOptions so;
  const mapping::SurfaceGrid s = bumpy_surface(so);
  backend::PenaltyMincoOptions o;
  o.v_max = 0.3;  // so that the velocity penalty is active
  o.a_max = 0.2;
  Eigen::Matrix3d head, tail;
  head << 1.0, 1.0, 0.5, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0;
  tail << 4.5, 5.0, 0.8, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0;
  backend::PenaltyMinco problem(s, o, head, tail, 4);
  // Waypoints near the wall and the ridge, a short duration: every penalty is active.
  std::vector<double> x = {1.8, 1.6, 0.6, 2.7, 3.4, 0.7, 3.0, 3.8, 0.7, backend::log_c2(0.8)};
  std::vector<double> grad(x.size());
  const double f0 = problem.cost(x.data(), grad.data());
  ASSERT_GT(problem.last_penalty(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double h = 1e-6;
    std::vector<double> up = x, down = x;
    up[i] += h;
    down[i] -= h;
    const double fd =
        (problem.cost(up.data(), nullptr) - problem.cost(down.data(), nullptr)) / (2.0 * h);
    EXPECT_NEAR(grad[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "variable " << i << " f " << f0;
  }
}

TEST(PenaltyMinco, NoPenaltyBelowTheLimitsAwayFromObstacles) {
  mapping::SurfaceOptions so;
  // A flat, open surface: no cost, no obstacle within the clearance of the middle.
  const int n = 100;
  const mapping::SurfaceGrid s(0.0, 0.0, n, n, std::vector<double>(n * n, 0.0), so);
  backend::PenaltyMincoOptions o;
  o.v_max = 0.5;
  Eigen::Matrix3d head, tail;
  head << 4.0, 5.0, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  tail << 6.0, 5.0, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  backend::PenaltyMinco problem(s, o, head, tail, 2);
  // 2 m in 2 x 4 s: a peak speed of about 1.875 x 0.25 = 0.47 m/s, under v_max.
  std::vector<double> x = {5.0, 5.0, 0.4, backend::log_c2(4.0)};
  problem.cost(x.data(), nullptr);
  EXPECT_EQ(problem.last_penalty(), 0.0);
  // The same in 2 x 1.5 s: about 1.25 m/s, over the limit.
  x.back() = backend::log_c2(1.5);
  problem.cost(x.data(), nullptr);
  EXPECT_GT(problem.last_penalty(), 0.0);
}

TEST(PenaltyMinco, ExpC2AndItsInverse) {
  for (double t : {0.05, 0.5, 1.0, 2.0, 30.0})
    EXPECT_NEAR(backend::exp_c2(backend::log_c2(t)), t, 1e-12);
  for (double tau : {-2.0, -0.3, 0.4, 3.0}) {
    const double fd = (backend::exp_c2(tau + 1e-7) - backend::exp_c2(tau - 1e-7)) / 2e-7;
    EXPECT_NEAR(backend::exp_c2_derivative(tau), fd, 1e-6);
  }
}

TEST(SurfaceAStar, FindsTheOnePassageThroughAWall) {
  mapping::SurfaceOptions so;
  so.cost_floor = 1e9;  // no terrain cost: the wall decides
  const int n = 50;
  std::vector<double> h(n * n, 0.0);
  // A wall across x = 2.5 m, one cell-wide gap at y in [4.0, 4.1).
  for (int j = 0; j < n; ++j)
    if (j != 40) h[static_cast<std::size_t>(25 * n + j)] = kNaN;
  const mapping::SurfaceGrid s(0.0, 0.0, n, n, h, so);
  frontend::SurfaceAStarOptions o;
  o.field_bias = 0.0;
  o.height_bias = 0.0;
  const frontend::SurfaceAStarResult r = frontend::surface_astar(s, 1.0, 1.0, 4.0, 1.0, o);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  bool through_gap = false;
  for (const auto& p : r.points) {
    int i, j;
    ASSERT_TRUE(s.cell_of(p.x(), p.y(), i, j));
    ASSERT_TRUE(s.ground(i, j));
    if (i == 25) through_gap = j == 40;
  }
  EXPECT_TRUE(through_gap);
  // The path's length is at least the distance via the gap, (1,1)->(2.55,4.05)->(4,1), and the
  // 8-connected path is within the octile detour of it (8 % at most).
  double length = 0.0;
  for (std::size_t i = 1; i < r.points.size(); ++i)
    length += (r.points[i] - r.points[i - 1]).norm();
  const double via_gap = std::hypot(1.55, 3.05) + std::hypot(1.45, 3.05);
  EXPECT_GT(length, via_gap - 0.2);
  EXPECT_LT(length, 1.09 * via_gap + 0.2);
  // Closing the gap leaves no path.
  h[static_cast<std::size_t>(25 * n + 40)] = kNaN;
  const mapping::SurfaceGrid closed(0.0, 0.0, n, n, h, so);
  EXPECT_EQ(frontend::surface_astar(closed, 1.0, 1.0, 4.0, 1.0, o).status, PlanStatus::kNoPath);
}

TEST(SurfaceAStar, ClimbsAtMostOneVoxelPerStep) {
  mapping::SurfaceOptions so;
  so.cost_floor = 1e9;
  const int n = 30;
  std::vector<double> h(n * n, 0.0);
  // A step of 0.45 m (more than one 0.2 m voxel) across x = 1.5 m everywhere but a ramp of
  // 0.1 m steps at y >= 2.5 m.
  for (int i = 15; i < n; ++i)
    for (int j = 0; j < n; ++j) h[static_cast<std::size_t>(i * n + j)] = 0.45;
  for (int j = 25; j < n; ++j)
    for (int i = 12; i < 15; ++i) h[static_cast<std::size_t>(i * n + j)] = 0.1 * (i - 11);
  const mapping::SurfaceGrid s(0.0, 0.0, n, n, h, so);
  frontend::SurfaceAStarOptions o;
  o.height_bias = 0.0;
  const frontend::SurfaceAStarResult r = frontend::surface_astar(s, 0.5, 0.5, 2.5, 0.5, o);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  double max_y = 0.0;
  for (const auto& p : r.points) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 2.5);  // it went round by the ramp
}

TEST(WangKinematics, HeadingFollowsTheVelocity) {
  // A quarter circle of radius 1 at 0.5 m/s, as a quintic fit is not needed: a straight line
  // along +y gives heading pi / 2 and no yaw rate.
  PiecewiseQuintic q;
  q.durations = Eigen::VectorXd::Constant(1, 2.0);
  q.coeffs = Eigen::MatrixXd::Zero(6, 3);
  q.coeffs(1, 1) = 0.5;  // y = 0.5 t
  const auto k = methods::kinematics_along_velocity(q, 0.01, 0.0);
  ASSERT_EQ(k.size(), 201u);
  for (const auto& s : k) {
    EXPECT_NEAR(s.yaw, kPi / 2, 1e-12);
    EXPECT_NEAR(s.yaw_rate, 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace uneven

namespace uneven {
namespace {

TEST(PenaltyMinco, OptimisesAPathOnOpenGroundTowardsTheSpeedLimit) {
  mapping::SurfaceOptions so;
  const int n = 100;
  const mapping::SurfaceGrid s(0.0, 0.0, n, n, std::vector<double>(n * n, 0.0), so);
  const std::vector<Eigen::Vector3d> points = {
      {2, 2, 0.4}, {3, 2.5, 0.4}, {4, 3, 0.4}, {5, 3.2, 0.4}, {6, 3, 0.4}};
  auto peak_speed = [&](double rho_velocity, backend::PenaltyMincoResult* out) {
    backend::PenaltyMincoOptions o;
    o.v_max = 0.5;
    o.rho_velocity = rho_velocity;
    *out = backend::optimize_penalty_minco(s, o, points, {0.05, 0, 0}, {0.05, 0, 0}, 1.2 / 0.5);
    double vmax = 0.0;
    for (double t = 0.0; t <= out->trajectory.total_duration(); t += 0.01)
      vmax = std::max(vmax, out->trajectory.eval(t, 1).norm());
    return vmax;
  };
  backend::PenaltyMincoResult r;
  // Their weights: time costs 1 000 per second while (|v|^2 - v_max^2)^3 is tiny for a robot
  // of 0.5 m/s (about dv^3), so the optimum drives well beyond the limit.
  const double v_theirs = peak_speed(1000.0, &r);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.cost_final, r.cost_initial) << r.solver_result << " " << r.evaluations;
  EXPECT_GT(v_theirs, 0.6);
  // A velocity weight that dominates the time weight holds the limit to a few per cent.
  const double v_stiff = peak_speed(1e9, &r);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(v_stiff, 0.45) << r.solver_result << " " << r.evaluations;
  EXPECT_LT(v_stiff, 0.55) << r.solver_result << " " << r.evaluations;
}

}  // namespace
}  // namespace uneven
