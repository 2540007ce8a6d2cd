// The stages of the method `putn` against facts known without the code: the plane-fit
// traversability of analytic surfaces, the GPR on cases solvable by hand, the NMPC rollout on a
// straight line, PF-RRT* across open ground and around a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"
#include "uneven/backend/gpr.hpp"
#include "uneven/backend/nmpc_rollout.hpp"
#include "uneven/frontend/pf_rrt_star.hpp"
#include "uneven/mapping/voxel_surface.hpp"

namespace uneven {
namespace {

/// Points every 2 cm on z = f(x, y) over [0, size]^2.
template <typename F>
std::vector<Point3> surface_points(double size, F f) {
  std::vector<Point3> p;
  for (double x = 0.01; x < size; x += 0.02)
    for (double y = 0.01; y < size; y += 0.02)
      p.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(f(x, y))});
  return p;
}

TEST(PutnPlaneFit, APlaneAtTwentyDegreesHasSlopeTwentyAndNoRoughness) {
  const double t = std::tan(20.0 * kPi / 180.0);
  const mapping::VoxelGrid grid(surface_points(6.0, [t](double x, double) { return t * x; }), 0.1);
  const auto s = grid.surface(3.0, 3.0);
  ASSERT_TRUE(s);
  mapping::PlaneScoreOptions o;
  const auto fit = grid.fit(*s, o);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->slope_deg, 20.0, 1.0);
  // Voxel centres scatter by at most half a voxel about the plane: (0.05)^4 at most per voxel.
  EXPECT_LT(fit->flatness, 6.25e-6);
  EXPECT_EQ(fit->sparsity, 0.0);
  // tau = 0.4 (4000 f + 0.4 x 20) ~ 3.2, capped at 1: their node's weights make 20 deg a wall.
  EXPECT_DOUBLE_EQ(fit->tau, 1.0);
  o.w_slope = 0.01;
  o.w_flatness = 0.0;
  EXPECT_NEAR(grid.fit(*s, o)->tau, 0.4 * 0.01 * fit->slope_deg, 1e-12);
}

TEST(PutnPlaneFit, AStepEmptiesColumnsAndGivesTheSparsityTerm) {
  // A 1 m step at x = 3: seen from its top edge, the lower half of the box lies 10 voxels below
  // the +-3 voxel window, so those columns are empty.
  const mapping::VoxelGrid grid(
      surface_points(6.0, [](double x, double) { return x < 3.0 ? 0.0 : 1.0; }), 0.1);
  const auto s = grid.surface(3.05, 3.0);
  ASSERT_TRUE(s);
  const auto fit = grid.fit(*s, mapping::PlaneScoreOptions{});
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->sparsity, 1.0);  // ~half the columns empty: above ratio_max 0.4
  const auto flat = grid.fit(*grid.surface(4.5, 3.0), mapping::PlaneScoreOptions{});
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->sparsity, 0.0);
  EXPECT_NEAR(flat->slope_deg, 0.0, 1e-6);
}

TEST(PutnGpr, OnePointAndFarPointsAsByHand) {
  const backend::GprOptions o;
  const double sf2 = o.sigma_f * o.sigma_f, sn2 = o.sigma_n * o.sigma_n;
  // One training point, queried at itself: mean sf^2 / (sf^2 + sn^2) y, variance
  // sf^2 - sf^4 / (sf^2 + sn^2).
  const auto p = backend::gpr_predict({{0, 0, 0}}, {0.8}, {{0, 0, 0}, {100, 0, 0}}, o);
  EXPECT_NEAR(p.mean[0], sf2 / (sf2 + sn2) * 0.8, 1e-12);
  EXPECT_NEAR(p.variance[0], sf2 - sf2 * sf2 / (sf2 + sn2), 1e-12);
  // Far from every training point: the prior (mean 0, variance sf^2).
  EXPECT_NEAR(p.mean[1], 0.0, 1e-12);
  EXPECT_NEAR(p.variance[1], sf2, 1e-12);
  // Two points 100 length scales apart do not see each other: each as if alone.
  const auto q = backend::gpr_predict({{0, 0, 0}, {100, 0, 0}}, {0.8, 0.2}, {{100, 0, 0}}, o);
  EXPECT_NEAR(q.mean[0], sf2 / (sf2 + sn2) * 0.2, 1e-12);
}

TEST(PutnNmpc, AStraightLineIsDrivenToTheGoalAtAboutTheReferenceSpeed) {
  backend::NmpcOptions o;
  std::vector<Eigen::Vector2d> path;
  for (int i = 0; i <= 40; ++i) path.emplace_back(0.1 * i, 0.0);  // 4 m, every v_max T
  const auto flat = [](double, double, double, double& cp, double& cr, double& sp) {
    cp = cr = 1.0;
    sp = 0.0;
  };
  const auto r = backend::nmpc_rollout(path, {0.0, 0.0, 0.0}, flat, o, 5000);
  ASSERT_TRUE(r.reached);
  const auto& k = r.kinematics;
  EXPECT_NEAR(k.back().x, 4.0, o.goal_tolerance_m + 0.05);
  EXPECT_NEAR(k.back().y, 0.0, 1e-5);  // the gradient is by finite differences
  // Mid-way the robot drives steadily behind the reference's pace of 0.5 m/s (0.1 m per 0.2 s
  // step): their R = 0.2 on v costs speed, so the optimum lags (0.36 m/s measured).
  double mid = 0.0;
  for (const auto& s : k)
    if (std::abs(s.x - 2.0) < 0.02) mid = std::hypot(s.vx, s.vy);
  EXPECT_GT(mid, 0.6 * o.v_max);
  EXPECT_LE(mid, o.v_max + 1e-12);
  EXPECT_NEAR(std::hypot(k.back().vx, k.back().vy), 0.0, 1e-9);  // stopped
}

TEST(PutnPfRrtStar, CrossesOpenGroundAndGoesAroundAWall) {
  // Flat ground with a 1 m high wall (its faces too) across x = 2.5 except for a gap at y > 4.
  std::vector<Point3> points = surface_points(6.0, [](double, double) { return 0.0; });
  for (double x = 2.41; x < 2.6; x += 0.02)
    for (double y = 0.01; y < 4.0; y += 0.02)
      for (double z = 0.02; z <= 1.0; z += 0.02)
        points.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
  const mapping::VoxelGrid grid(points, 0.1);
  frontend::PfRrtStarOptions o;
  o.x_min = o.y_min = 0.0;
  o.x_max = o.y_max = 6.0;
  o.iterations_per_call = 1500;  // a unit test's budget
  const auto r = frontend::pf_rrt_star(grid, {1.0, 1.0}, {4.0, 1.0}, o, 3);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  double top = 0.0;
  for (const auto& p : r.path) top = std::max(top, p.y());
  EXPECT_GT(top, 3.9);                                 // through the gap
  for (const auto& p : r.path) EXPECT_LT(p.z(), 0.5);  // never on the wall
  // Open ground: the path is within the informed ellipse of the straight line.
  const auto open = frontend::pf_rrt_star(grid, {0.5, 5.0}, {5.5, 5.5}, o, 3);
  ASSERT_EQ(open.status, PlanStatus::kOk) << open.message;
  double length = 0.0;
  for (std::size_t i = 1; i < open.path.size(); ++i)
    length += (open.path[i] - open.path[i - 1]).norm();
  EXPECT_LT(length, std::hypot(5.0, 0.5) + 1.5);
}

}  // namespace
}  // namespace uneven
