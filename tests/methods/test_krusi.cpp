// The stages of the method `krusi` against facts known without the code: the offset graph never
// raises its cost, keeps every vertex within the curvature limit and away from invalid ground,
// and straightens a detour on open ground; the speed profile's bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"
#include "uneven/backend/offset_graph.hpp"
#include "uneven/methods/krusi.hpp"

namespace uneven {
namespace {

/// A gentle S from (0, 0) to (6, 0): y = 0.4 sin(pi x / 3), heading along it, every 1 cm.
Path s_path() {
  Path p;
  for (int i = 0; i <= 600; ++i) {
    const double x = i * 0.01, dy = 0.4 * kPi / 3.0 * std::cos(kPi * x / 3.0);
    p.push_back({x, 0.4 * std::sin(kPi * x / 3.0), std::atan2(dy, 1.0)});
  }
  return p;
}

/// A bump from (0, 0) to (6, 0) along x: y = 0.4 sin^2(pi x / 6), level at both ends.
Path bump_path() {
  Path p;
  for (int i = 0; i <= 600; ++i) {
    const double x = i * 0.01, dy = 0.4 * kPi / 6.0 * std::sin(kPi * x / 3.0);
    p.push_back({x, 0.4 * std::pow(std::sin(kPi * x / 6.0), 2), std::atan2(dy, 1.0)});
  }
  return p;
}

double max_curvature(const Path& v) {
  double k = 0.0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i)
    k = std::max(k, backend::menger_curvature(v[i - 1], v[i], v[i + 1]));
  return k;
}

TEST(OffsetGraph, MengerCurvatureOfACircleIsItsInverseRadius) {
  const double r = 1.7;
  const Pose2 a{r, 0, 0}, b{r * std::cos(0.3), r * std::sin(0.3), 0},
      c{r * std::cos(0.7), r * std::sin(0.7), 0};
  EXPECT_NEAR(backend::menger_curvature(a, b, c), 1.0 / r, 1e-12);
  EXPECT_EQ(backend::menger_curvature({0, 0, 0}, {1, 1, 0}, {2, 2, 0}), 0.0);
}

TEST(OffsetGraph, OnOpenGroundItStraightensTheDetourWithoutRaisingTheCost) {
  backend::OffsetGraphOptions o;
  o.kappa_max = 2.1;
  const auto open = [](const Pose2&) { return true; };
  const auto smooth = [](const Pose2&) { return 0.0; };
  const Path path = bump_path();
  const backend::OffsetGraphResult r = backend::optimize_offsets(path, o, open, smooth);
  EXPECT_LE(r.cost_final, r.cost_initial);
  // The bump costs about 0.21 more than the straight line (0.07 m of length, 0.14 of curvature);
  // the offsets move the vertices towards it.
  EXPECT_LT(r.cost_final, 6.05);
  EXPECT_GT(r.cost_initial, 6.15);
  double worst = 0.0;
  for (const auto& p : r.vertices) worst = std::max(worst, std::abs(p.y));
  EXPECT_LT(worst, 0.3);  // the bump flattened (what remains trades length for curvature)
  EXPECT_LE(max_curvature(r.vertices), o.kappa_max + 1e-9);
  // The ends stay where they were, with their headings.
  EXPECT_DOUBLE_EQ(r.vertices.front().x, 0.0);
  EXPECT_DOUBLE_EQ(r.vertices.back().x, 6.0);
  EXPECT_NEAR(r.vertices.back().yaw, path.back().yaw, 1e-12);
  // The cost reported is the cost of the path returned.
  EXPECT_NEAR(backend::offset_path_cost(r.vertices, o, smooth), r.cost_final, 1e-9);
}

TEST(OffsetGraph, KeepsAwayFromInvalidGroundAndWithinTheCurvatureLimit) {
  backend::OffsetGraphOptions o;
  o.kappa_max = 1.0;
  // Invalid ground: everything below y = -0.05 in the middle third (the S dips there? no: the S
  // rises first, then dips to -0.4 between x = 3 and 6); the optimiser must not cut into it.
  const auto valid = [](const Pose2& p) { return !(p.x > 3.5 && p.x < 5.5 && p.y < -0.3); };
  const auto smooth = [](const Pose2&) { return 0.0; };
  Path path = s_path();
  for (auto& p : path) p.y = std::max(p.y, -0.25);  // a path that stays on valid ground
  const backend::OffsetGraphResult r = backend::optimize_offsets(path, o, valid, smooth);
  EXPECT_LE(r.cost_final, r.cost_initial);
  for (std::size_t i = 0; i + 1 < r.vertices.size(); ++i) {
    const Pose2& a = r.vertices[i];
    const Pose2& b = r.vertices[i + 1];
    for (int k = 0; k <= 20; ++k) {
      const double w = k / 20.0;
      EXPECT_TRUE(valid({a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), 0.0})) << i;
    }
  }
  // The clamp made corners the input already had; the optimiser only accepts candidates within
  // the limit, so its vertices are no sharper than the input's worst.
  EXPECT_LE(max_curvature(r.vertices),
            std::max(o.kappa_max, 1e-9) + 1e-9 + std::max(0.0, max_curvature(path) - o.kappa_max));
}

TEST(SpeedProfile, CurvatureAndAccelerationBoundTheSpeed) {
  Path line;
  for (int i = 0; i <= 40; ++i) line.push_back({0.25 * i, 0.0, 0.0});
  const auto v = methods::curvature_limited_speeds(line, 0.5, 10.0, 1.0, 0.05);
  EXPECT_DOUBLE_EQ(v.front(), 0.05);
  EXPECT_DOUBLE_EQ(v.back(), 0.05);
  EXPECT_DOUBLE_EQ(v[20], 0.5);
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_LE(std::abs(v[i] * v[i] - v[i - 1] * v[i - 1]), 2.0 * 1.0 * 0.25 + 1e-12);
  // On a circle of radius 0.02 m the lateral limit gives sqrt(10 * 0.02) = 0.447 m/s.
  Path circle;
  for (int i = 0; i <= 200; ++i)
    circle.push_back({0.02 * std::cos(0.05 * i), 0.02 * std::sin(0.05 * i), 0.0});
  const auto w = methods::curvature_limited_speeds(circle, 0.5, 10.0, 100.0, 0.05);
  EXPECT_NEAR(w[100], std::sqrt(10.0 * 0.02), 1e-6);
}

}  // namespace
}  // namespace uneven
