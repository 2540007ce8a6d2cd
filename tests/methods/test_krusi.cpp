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

TEST(TimedCurve, TheBSplineStartsAndEndsOnThePathWithTheCurvatureOfItsFormula) {
  // A regular polygon: legs L, turning theta at every vertex. Worked by hand from the spline's
  // basis: at a vertex the curve point is (P- + 4 P + P+) / 6, B' = (P+ - P-) / 2 and
  // B'' = P- - 2 P + P+, so kappa = L^2 sin(theta) / (L cos(theta / 2))^3.
  const double len = 0.5, theta = 0.6;
  Path poly{{0.0, 0.0, 0.0}};
  double h = 0.0;
  for (int i = 0; i < 8; ++i) {
    poly.push_back({poly.back().x + len * std::cos(h), poly.back().y + len * std::sin(h), 0.0});
    h += theta;
  }
  const int per_edge = 50;
  const auto c = methods::bspline_curve(poly, per_edge);
  ASSERT_EQ(c.size(), 8u * per_edge + 1);
  EXPECT_NEAR(c.front().x, 0.0, 1e-12);
  EXPECT_NEAR(c.front().y, 0.0, 1e-12);
  EXPECT_NEAR(c.front().tx, 1.0, 1e-12);
  EXPECT_NEAR(c.front().kappa, 0.0, 1e-12);
  EXPECT_NEAR(c.back().x, poly.back().x, 1e-12);
  EXPECT_NEAR(c.back().y, poly.back().y, 1e-12);
  EXPECT_NEAR(c.back().kappa, 0.0, 1e-12);
  const double expected = std::sin(theta) / (len * std::pow(std::cos(theta / 2), 3));
  for (int vertex = 2; vertex <= 6; ++vertex)
    EXPECT_NEAR(c[static_cast<std::size_t>(vertex * per_edge)].kappa, expected, 1e-9) << vertex;
  // Arc length grows, tangents are unit.
  for (std::size_t i = 1; i < c.size(); ++i) {
    EXPECT_GT(c[i].s, c[i - 1].s);
    EXPECT_NEAR(std::hypot(c[i].tx, c[i].ty), 1.0, 1e-12);
  }
}

TEST(TimedCurve, CurvatureAndAccelerationBoundTheSpeed) {
  Path line;
  for (int i = 0; i <= 40; ++i) line.push_back({0.25 * i, 0.0, 0.0});
  const auto c = methods::bspline_curve(line, 10);
  const auto v = methods::curvature_limited_speeds(c, 0.5, 10.0, 1.0, 0.05);
  ASSERT_EQ(v.size(), c.size());
  EXPECT_DOUBLE_EQ(v.front(), 0.05);
  EXPECT_DOUBLE_EQ(v.back(), 0.05);
  EXPECT_DOUBLE_EQ(v[v.size() / 2], 0.5);
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_LE(std::abs(v[i] * v[i] - v[i - 1] * v[i - 1]),
              2.0 * 1.0 * (c[i].s - c[i - 1].s) + 1e-12);
  // On a polygon of curvature 5 1/m (by the formula above) the lateral limit gives
  // sqrt(10 / 5) = 1.41 > v_max: v_max; at 10 m/s^2 and curvature 50, sqrt(0.2) = 0.447.
  Path poly{{0.0, 0.0, 0.0}};
  double h = 0.0;
  const double len = 0.02, theta = 0.8;
  for (int i = 0; i < 40; ++i) {
    poly.push_back({poly.back().x + len * std::cos(h), poly.back().y + len * std::sin(h), 0.0});
    h += theta;
  }
  const auto pc = methods::bspline_curve(poly, 10);
  const auto w = methods::curvature_limited_speeds(pc, 0.5, 10.0, 100.0, 0.05);
  for (std::size_t i = 0; i < w.size(); ++i)
    EXPECT_LE(w[i], std::sqrt(10.0 / std::max(1e-9, std::abs(pc[i].kappa))) + 1e-12);
  const std::size_t mid = 20 * 10;
  EXPECT_NEAR(w[mid], std::sqrt(10.0 / pc[mid].kappa), 1e-9);
  EXPECT_LT(w[mid], 0.5);
}

}  // namespace
}  // namespace uneven
