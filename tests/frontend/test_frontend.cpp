#include <gtest/gtest.h>

#include <cmath>

#include "../backend/backend_fixtures.hpp"
#include "../mapping/map_fixtures.hpp"
#include "guide_chain.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/random.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/frontend/initial_guess.hpp"
#include "xy_guide.hpp"

namespace uneven::frontend {
namespace {

/// A 5 x 5 m map with a steep hill in the middle (its flanks exceed c_min) and, for the
/// unreachable case, a steep circular ridge around (1.5, 1.5).
/// `tiled`: the same terrain as a tiled map computed on demand (no regions labelled).
mapping::TerrainMap obstacle_map(bool ring, bool tiled = false) {
  auto f = [ring](double x, double y) {
    const double r = std::hypot(x, y);
    double z = 1.5 * std::exp(-r * r / (2 * 0.35 * 0.35));
    if (ring) {
      const double rr = std::hypot(x - 1.5, y - 1.5);
      z += 0.8 * std::exp(-std::pow((rr - 0.6) / 0.12, 2));
    }
    return z;
  };
  const auto pts = test::sample_surface(f, 2.7, 0.02);
  config::MappingConfig m;
  m.bounds = {-2.5, 2.5, -2.5, 2.5};
  m.yaw_cells = 32;
  if (tiled) {
    mapping::TiledSource src;
    src.points = pts;
    src.spec = mapping::GridSpec::from_config(m);
    src.mapping = m;
    src.options.tile_cells = 8;
    src.options.tile_yaws = 4;
    return mapping::TerrainMap(std::move(src), config::LimitsConfig{}, m.unknown_policy);
  }
  return mapping::TerrainMap(mapping::build_pose_map(pts, m, 0, false), config::LimitsConfig{},
                             m.unknown_policy);
}

config::Config planner_config(config::FrontEndKind kind) {
  config::Config c;
  // The forward car: the tests of the Reeds-Shepp front end say so where they use it.
  c.frontend.state_space = config::StateSpaceKind::kDubins;
  c.mapping.bounds = {-2.5, 2.5, -2.5, 2.5};
  c.frontend.planner = kind;
  c.frontend.max_iterations = 20000;
  c.frontend.time_limit_s = 300.0;  // iteration budgets decide, also in slow sanitizer builds
  return c;
}

class FrontEndTest : public ::testing::TestWithParam<config::FrontEndKind> {
 protected:
  static void SetUpTestSuite() {
    open_ = new mapping::TerrainMap(obstacle_map(false));
    ring_ = new mapping::TerrainMap(obstacle_map(true));
  }
  static void TearDownTestSuite() {
    delete open_;
    delete ring_;
  }
  static mapping::TerrainMap* open_;
  static mapping::TerrainMap* ring_;
};
mapping::TerrainMap* FrontEndTest::open_ = nullptr;
mapping::TerrainMap* FrontEndTest::ring_ = nullptr;

TEST_P(FrontEndTest, FindsAValidPathAroundTheHill) {
  const auto cfg = planner_config(GetParam());
  const auto fe = make_front_end(config::front_end_options(cfg), *open_);
  const PoseChecker checker(*open_, cfg.frontend.occupancy);
  ASSERT_FALSE(checker.valid(0.35, 0.0, 0.0)) << "the hill flank must be an obstacle";
  const Pose2 start{-2.0, -0.1, 0.0}, goal{2.0, 0.2, 0.3};
  const FrontEndResult r = fe->plan(start, goal, 7);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  ASSERT_GE(r.path.size(), 10u);
  EXPECT_DOUBLE_EQ(r.path.front().x, start.x);
  EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(r.path.back().y, goal.y);
  EXPECT_DOUBLE_EQ(r.path.back().yaw, goal.yaw);
  // Re-checked densely (5 mm, a tenth of a cell) against the map: every pose is traversable.
  EXPECT_EQ(first_invalid_pose(checker, r.path, 0.005), -1);
  EXPECT_GT(r.length_m, 4.0);
  EXPECT_NEAR(r.length_m, path_length(r.path), 0.02 * r.length_m);
  // Forward driving within the turning radius: |d yaw / d s| <= 1 / R (with sampling slack).
  const double kappa_max = 1.0 / turning_radius(cfg.vehicle);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double ds = std::hypot(r.path[i].x - r.path[i - 1].x, r.path[i].y - r.path[i - 1].y);
    if (ds < 1e-4) continue;
    EXPECT_LE(std::abs(wrap_angle(r.path[i].yaw - r.path[i - 1].yaw)) / ds,
              kappa_max * 1.05 + 1e-3);
    // Heading agrees with the direction of travel (no reversing).
    const double dir = std::atan2(r.path[i].y - r.path[i - 1].y, r.path[i].x - r.path[i - 1].x);
    EXPECT_LT(std::abs(wrap_angle(dir - r.path[i].yaw)), 0.2);
  }
}

TEST_P(FrontEndTest, InvalidEndpointsAreStatuses) {
  const auto fe = make_front_end(config::front_end_options(planner_config(GetParam())), *open_);
  FrontEndResult r = fe->plan({-9.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_NE(r.message.find("outside the map"), std::string::npos) << r.message;
  r = fe->plan({-2.0, 0.0, 0.0}, {0.35, 0.0, 0.0}, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_NE(r.message.find("non-traversable"), std::string::npos) << r.message;
  r = fe->plan({-2.0, 0.0, 0.0}, {-2.0, 0.0, 0.0}, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  r = fe->plan({-2.0, 0.0, std::nan("")}, {2.0, 0.0, 0.0}, 1);
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
}

TEST_P(FrontEndTest, UnreachableGoalIsNoPath) {
  auto cfg = planner_config(GetParam());
  // The iteration budget decides; the clock is only a safety net (generous for loaded CI machines).
  cfg.frontend.max_iterations = 1000;
  cfg.frontend.hybrid_max_expansions = 20000;
  cfg.frontend.time_limit_s = 60.0;
  const auto fe = make_front_end(config::front_end_options(cfg), *ring_);
  // The goal is inside the ring: a region of its own, so the answer comes before any search.
  EXPECT_NE(ring_->region(-2.0, -2.0), ring_->region(1.5, 1.5));
  const FrontEndResult r = fe->plan({-2.0, -2.0, 0.0}, {1.5, 1.5, 0.0}, 3);
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_NE(r.message.find("separate regions"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.iterations, 0);
  // Outside the ring the ground is one region: the search runs (and finds the path).
  EXPECT_EQ(ring_->region(-2.0, -2.0), ring_->region(2.0, -2.0));
}

TEST_P(FrontEndTest, AGoalInAClosedPocketOfATiledMapIsNoPathBeforeTheWholeBudget) {
  auto cfg = planner_config(GetParam());
  cfg.frontend.max_iterations = 4000;
  cfg.frontend.hybrid_max_expansions = 40000;
  cfg.frontend.time_limit_s = 300.0;
  const mapping::TerrainMap tiled = obstacle_map(true, true);
  ASSERT_NE(tiled.tiles(), nullptr);
  EXPECT_EQ(tiled.region(1.5, 1.5), mapping::TerrainMap::kRegionUnknown);
  // The same question on the whole grid is left to its region labels (check_endpoints).
  EXPECT_NE(closed_pocket_reason(tiled, {-2.0, -2.0, 0.0}, {1.5, 1.5, 0.0}), "");
  EXPECT_EQ(closed_pocket_reason(*ring_, {-2.0, -2.0, 0.0}, {1.5, 1.5, 0.0}), "");
  const auto fe = make_front_end(config::front_end_options(cfg), tiled);
  const FrontEndResult r = fe->plan({-2.0, -2.0, 0.0}, {1.5, 1.5, 0.0}, 3);
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_NE(r.message.find("the goal lies in a closed pocket"), std::string::npos) << r.message;
  // Asked once, a tenth into the budget: the search stops there instead of running it out.
  const long long budget = GetParam() == config::FrontEndKind::kHybridAStar
                               ? cfg.frontend.hybrid_max_expansions
                               : cfg.frontend.max_iterations;
  EXPECT_EQ(r.iterations, budget / kPocketTestDivisor) << r.message;
  // The open side of the same map is no pocket: the search goes on and finds its path.
  const FrontEndResult open = fe->plan({-2.0, -2.0, 0.0}, {2.0, -2.0, 0.0}, 3);
  EXPECT_EQ(open.status, PlanStatus::kOk) << open.message;
}

INSTANTIATE_TEST_SUITE_P(AllFrontEnds, FrontEndTest,
                         ::testing::Values(config::FrontEndKind::kRrtStar,
                                           config::FrontEndKind::kInformedRrtStar,
                                           config::FrontEndKind::kBitStar,
                                           config::FrontEndKind::kHybridAStar),
                         [](const auto& param_info) {
                           switch (param_info.param) {
                             case config::FrontEndKind::kRrtStar:
                               return std::string("rrtstar");
                             case config::FrontEndKind::kInformedRrtStar:
                               return std::string("informed_rrtstar");
                             case config::FrontEndKind::kBitStar:
                               return std::string("bitstar");
                             default:
                               return std::string("hybrid_astar");
                           }
                         });

TEST(FrontEndSeeds, SameSeedSamePathDifferentSeedDifferentPath) {
  const mapping::TerrainMap map = obstacle_map(false);
  const auto fe = make_front_end(
      config::front_end_options(planner_config(config::FrontEndKind::kRrtStar)), map);
  const Pose2 start{-2.0, -0.1, 0.0}, goal{2.0, 0.2, 0.3};
  const auto a = fe->plan(start, goal, 11), b = fe->plan(start, goal, 11),
             c = fe->plan(start, goal, 12);
  ASSERT_EQ(a.status, PlanStatus::kOk);
  ASSERT_EQ(c.status, PlanStatus::kOk);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].x, b.path[i].x);
    EXPECT_EQ(a.path[i].yaw, b.path[i].yaw);
  }
  EXPECT_EQ(a.iterations, b.iterations);
  bool differs = a.path.size() != c.path.size();
  for (std::size_t i = 0; !differs && i < a.path.size(); ++i) differs = a.path[i].x != c.path[i].x;
  EXPECT_TRUE(differs);
}

/// Moves of a path against its heading: the number of reversing steps.
int reversing_steps(const Path& path) {
  int n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double mid = path[i - 1].yaw + 0.5 * wrap_angle(path[i].yaw - path[i - 1].yaw);
    n += (path[i].x - path[i - 1].x) * std::cos(mid) + (path[i].y - path[i - 1].y) * std::sin(mid) <
         -1e-9;
  }
  return n;
}

TEST(ReedsShepp, ReversesOutOfABorderAForwardCarCannotLeave) {
  // 0.2 m from the border, facing it: a forward car needs one turning radius (0.57 m) to turn
  // away, so it has no path; a car that may reverse backs out and turns.
  const mapping::TerrainMap map = obstacle_map(false);
  config::Config cfg = planner_config(config::FrontEndKind::kRrtStar);
  cfg.frontend.max_iterations = 3000;
  const Pose2 start{2.3, 0.4, 0.0}, goal{-2.0, 0.0, kPi};
  const FrontEndResult forward =
      make_front_end(config::front_end_options(cfg), map)->plan(start, goal, 5);
  EXPECT_EQ(forward.status, PlanStatus::kNoPath) << forward.message;

  cfg.frontend.state_space = config::StateSpaceKind::kReedsShepp;
  const auto fe = make_front_end(config::front_end_options(cfg), map);
  const FrontEndResult r = fe->plan(start, goal, 5);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_DOUBLE_EQ(r.path.front().x, start.x);
  EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(r.path.back().yaw, wrap_angle(goal.yaw));
  const PoseChecker checker(map, cfg.frontend.occupancy);
  EXPECT_EQ(first_invalid_pose(checker, r.path, 0.005), -1);
  EXPECT_GT(reversing_steps(r.path), 10);
  const auto segments = split_at_cusps(r.path);
  ASSERT_GE(segments.size(), 2u);
  EXPECT_EQ(segments.front().direction, -1);  // it must back away from the border first
  // Within the turning radius on both sides of every cusp (with sampling slack).
  const double kappa_max = 1.0 / turning_radius(cfg.vehicle);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double ds = std::hypot(r.path[i].x - r.path[i - 1].x, r.path[i].y - r.path[i - 1].y);
    if (ds > 1e-4) {
      EXPECT_LE(std::abs(wrap_angle(r.path[i].yaw - r.path[i - 1].yaw)) / ds,
                kappa_max * 1.05 + 1e-3);
    }
  }
  // Same seed, same path; another seed, another path.
  const FrontEndResult again = fe->plan(start, goal, 5), other = fe->plan(start, goal, 6);
  ASSERT_EQ(again.path.size(), r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) EXPECT_EQ(again.path[i].x, r.path[i].x);
  ASSERT_EQ(other.status, PlanStatus::kOk);
  bool differs = other.path.size() != r.path.size();
  for (std::size_t i = 0; !differs && i < r.path.size(); ++i)
    differs = other.path[i].x != r.path[i].x;
  EXPECT_TRUE(differs);
}

TEST(ReedsShepp, AReversePenaltyMakesTheCarPreferDrivingForward) {
  // Twelve queries with random headings: the shortest curves reverse much of the way; with
  // reverse driving counted 4 times the planner reverses far less (over all queries; a single
  // query may keep its reverse stretch when RRT* finds no forward alternative in its budget).
  const mapping::TerrainMap map = obstacle_map(false);
  config::Config cfg = planner_config(config::FrontEndKind::kRrtStar);
  cfg.frontend.state_space = config::StateSpaceKind::kReedsShepp;
  // The sampling the numbers below were measured with: with the endpoint lines at 0.2 (the
  // default since 2026-12-19) the plain planner itself reverses less (23.6 of ~58 m), while the
  // weighted one stays at 14.0 m; the comparison is about the penalty, not the sampler.
  cfg.frontend.endpoint_bias = 0.1;
  cfg.frontend.goal_bias = 0.1;
  const auto plain_fe = make_front_end(config::front_end_options(cfg), map);
  cfg.frontend.reverse_penalty = 4.0;
  const auto weighted_fe = make_front_end(config::front_end_options(cfg), map);
  const PoseChecker checker(map, cfg.frontend.occupancy);
  Rng rng(21);
  double plain = 0.0, weighted = 0.0, plain_length = 0.0, weighted_length = 0.0;
  for (int q = 0; q < 12; ++q) {
    const Pose2 start{-2.0, rng.uniform(-2.0, 2.0), rng.uniform(-kPi, kPi)};
    const Pose2 goal{2.0, rng.uniform(-2.0, 2.0), rng.uniform(-kPi, kPi)};
    const FrontEndResult a = plain_fe->plan(start, goal, 100 + q),
                         b = weighted_fe->plan(start, goal, 100 + q);
    ASSERT_EQ(a.status, PlanStatus::kOk) << a.message;
    ASSERT_EQ(b.status, PlanStatus::kOk) << b.message;
    EXPECT_EQ(first_invalid_pose(checker, b.path, 0.005), -1);
    plain += reverse_length(a.path);
    weighted += reverse_length(b.path);
    plain_length += a.length_m;
    weighted_length += b.length_m;
  }
  // Measured: 33.4 of 64.6 m reversing plain, 17.9 of 66.3 m weighted (longer, mostly forward).
  // Before goal samples went to untried vertices (XyGridNN::set_once_queries) 31.9 and 14.7 m:
  // the first solution now comes from a sparser tree, where the penalty has fewer parents to
  // choose from.
  EXPECT_GT(plain, 0.2 * plain_length);
  EXPECT_GT(weighted_length, plain_length);
  EXPECT_LT(weighted, 0.6 * plain);
}

TEST(ReedsShepp, ACuspIsAStopThatSteepGroundAlongTheBodyCannotHold) {
  // A 35 degree plane (z rises with x) is within the attitude limit (cos 35 = 0.82 >= 0.8), but
  // gravity along a body axis pointing up it, 9.81 sin 35 = 5.6 m/s^2, exceeds a_lon = 5.
  const mapping::TerrainMap map = test::plane_map(0.61, 2.0);
  const PoseChecker checker(map, config::OccupancyRule::kYawAware);
  ASSERT_TRUE(checker.valid(0.0, 0.0, 0.0));
  EXPECT_FALSE(checker.can_stop({0.0, 0.0, 0.0}));      // facing up the slope
  EXPECT_FALSE(checker.can_stop({0.0, 0.0, kPi}));      // facing down it
  EXPECT_TRUE(checker.can_stop({0.0, 0.0, kPi / 2}));   // across it
  EXPECT_FALSE(checker.can_stop({9.0, 0.0, kPi / 2}));  // off the map
  double along = 0.0;
  map.can_stand(0.0, 0.0, kPi / 4, &along);  // half-way round: the slope along the body is smaller
  // x_b = the heading projected onto the plane along its normal: sin vphi_x =
  // sin a cos a cos psi / sqrt(cos^2 psi cos^2 a + sin^2 psi).
  const double ca = std::cos(0.61), sa = std::sin(0.61), cp = std::cos(kPi / 4),
               sp = std::sin(kPi / 4);
  EXPECT_NEAR(along, 9.81 * sa * ca * cp / std::sqrt(cp * cp * ca * ca + sp * sp), 0.05);
  EXPECT_TRUE(map.can_stand(0.0, 0.0, kPi / 4));
}

TEST(FrontEndStandstill, EveryPoseMustBeOneWhereTheRobotCanStand) {
  // The same 35 degree plane: with frontend.require_standstill the robot may cross it but not
  // face up or down it, and a start facing up it is refused with a message that says why.
  const mapping::TerrainMap map = test::plane_map(0.61, 2.0);
  const PoseChecker standing(map, config::OccupancyRule::kYawAware, true);
  EXPECT_FALSE(standing.valid(0.0, 0.0, 0.0));
  EXPECT_TRUE(standing.valid(0.0, 0.0, kPi / 2));
  const FrontEndResult r = check_endpoints(standing, {0.0, 0.0, 0.0}, {0.0, 1.0, kPi / 2});
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_NE(r.message.find("stand still"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("require_standstill"), std::string::npos) << r.message;
  // Planning across the slope (heading +-y) succeeds with every pose standable; without the
  // rule the same start facing up the slope is accepted.
  config::Config cfg;
  cfg.frontend.state_space = config::StateSpaceKind::kReedsShepp;
  for (const bool rule : {true, false}) {
    cfg.frontend.require_standstill = rule;
    const auto fe = make_front_end(config::front_end_options(cfg), map);
    const FrontEndResult across = fe->plan({-0.5, -1.0, kPi / 2}, {0.5, 1.0, kPi / 2}, 7);
    ASSERT_EQ(across.status, PlanStatus::kOk) << across.message;
    if (rule) {
      for (const Pose2& p : across.path)
        EXPECT_TRUE(map.can_stand(p.x, p.y, p.yaw)) << p.x << " " << p.yaw;
    }
    const FrontEndResult up = fe->plan({0.0, -1.0, 0.0}, {0.0, 1.0, kPi / 2}, 7);
    EXPECT_EQ(up.status, rule ? PlanStatus::kInvalidStart : PlanStatus::kOk) << up.message;
  }
}

TEST(FrontEndSampling, EndpointLinesReachAGoalAtTheEndOfACorridorInFewerIterations) {
  // The goal lies at the end of a straight corridor 0.3 m wide between rough walls: a curve
  // reaches it only along (near) its heading line, where uniform samples rarely fall. Sampling
  // that line (frontend.endpoint_bias) finds a path in fewer RRT* iterations on the same seeds.
  auto height = [](double x, double y) {
    const bool wall = x > -0.2 && x < 1.8 && std::abs(y) > 0.15 && std::abs(y) < 1.2;
    return wall ? 0.05 * std::sin(40.0 * x) * std::sin(40.0 * y) : 0.0;
  };
  config::MappingConfig m;
  m.bounds = {-2.0, 2.0, -2.0, 2.0};
  m.yaw_cells = 32;
  const mapping::TerrainMap map(
      mapping::build_pose_map(test::sample_surface(height, 2.5, 0.02), m, 0, false),
      config::LimitsConfig{}, m.unknown_policy);
  config::Config cfg;
  const Pose2 start{-1.5, -1.5, 0.0}, goal{1.5, 0.0, 0.0};
  long long iterations[2] = {0, 0};
  for (const double bias : {0.0, 0.1}) {
    cfg.frontend.endpoint_bias = bias;
    const auto fe = make_front_end(config::front_end_options(cfg), map);
    const PoseChecker checker(map, cfg.frontend.occupancy, cfg.frontend.require_standstill);
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const FrontEndResult r = fe->plan(start, goal, seed);
      ASSERT_EQ(r.status, PlanStatus::kOk) << "bias " << bias << ": " << r.message;
      EXPECT_EQ(first_invalid_pose(checker, r.path, 0.005), -1);
      EXPECT_NEAR(r.path.back().x, goal.x, 1e-6);
      iterations[bias > 0.0] += r.iterations;
    }
  }
  std::printf("iterations over 6 seeds: uniform %lld, endpoint lines %lld\n", iterations[0],
              iterations[1]);
  EXPECT_LT(iterations[1], iterations[0] / 2);
}

/// A square of `half` metres at 0.1 m and 16 yaws, level but for a rough ridge (blocked at every
/// heading) along x = 0 with a 1 m passage centred at y = `passage_y` (none when NaN).
config::MappingConfig ridge_mapping(double half) {
  config::MappingConfig m;
  m.bounds = {-half, half, -half, half};
  m.xy_resolution = 0.1;
  m.yaw_cells = 16;
  return m;
}
mapping::TerrainMap ridge_map(double half, double passage_y) {
  auto height = [passage_y](double x, double y) {
    const bool ridge = std::abs(x) < 0.3 && !(std::abs(y - passage_y) <= 0.5);
    return ridge ? 0.05 * std::sin(40.0 * x) * std::sin(40.0 * y) : 0.0;
  };
  const config::MappingConfig m = ridge_mapping(half);
  return mapping::TerrainMap(
      mapping::build_pose_map(test::sample_surface(height, half + 0.2, 0.05), m, 0, false),
      config::LimitsConfig{}, m.unknown_policy);
}

TEST(FrontEndSampling, AGuidedTreeFindsANarrowPassageFarOffTheLineInAFractionOfTheIterations) {
  // A rough ridge (blocked at every heading) across a 30 m square, one 1 m passage 13 m off the
  // line from start to goal: uniform samples rarely fall near it with a heading that crosses.
  // Samples about the xy shortest path (frontend.guide_bias) cross it in a fraction of the
  // iterations, on the same seeds (issue 32). Not shown here, and measured: with a second
  // ridge whose passage is offset the other way (the shortest xy path turns by ~100 degrees in
  // each passage), guided trees needed 2 074 iterations over 3 seeds against uniform 1 314 —
  // the guide hugs corners a car must approach straight (results/README.md, issue 32).
  const mapping::TerrainMap map = ridge_map(15.0, 3.0);
  config::Config cfg;
  cfg.mapping = ridge_mapping(15.0);
  cfg.frontend.max_iterations = 20000;
  cfg.frontend.iterations_per_m = 0.0;
  cfg.frontend.time_limit_s = 300.0;
  const Pose2 start{-10.0, -10.0, 0.0}, goal{10.0, -10.0, 0.0};  // 20 m: the guide's default
  // Uniform samples; the guide from the first sample; the default, from 2 % of the budget.
  long long iterations[3] = {0, 0, 0};
  int ok[3] = {0, 0, 0};
  cfg.frontend.guide_chain = false;  // the tree's sampling itself (the chain: below)
  for (int side = 0; side < 3; ++side) {
    cfg.frontend.guide_bias = side == 0 ? 0.0 : 0.5;
    cfg.frontend.guide_after = side == 1 ? 0.0 : 0.02;
    const auto fe = make_front_end(config::front_end_options(cfg), map);
    const PoseChecker checker(map, cfg.frontend.occupancy, cfg.frontend.require_standstill);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const FrontEndResult r = fe->plan(start, goal, seed);
      iterations[side] += r.iterations;  // a failure counts its whole budget
      if (r.status != PlanStatus::kOk) continue;
      ++ok[side];
      EXPECT_EQ(first_invalid_pose(checker, r.path, 0.005), -1);
    }
  }
  std::printf(
      "passage, 3 seeds: uniform %d ok in %lld iterations, guided from the start %d ok "
      "in %lld, from 2 %% of the budget %d ok in %lld\n",
      ok[0], iterations[0], ok[1], iterations[1], ok[2], iterations[2]);
  EXPECT_EQ(ok[1], 3);
  EXPECT_EQ(ok[2], 3);
  EXPECT_LT(iterations[1] * 4, iterations[0]);  // measured 261 against 2 098
}

/// A square of `half` metres at 0.1 m and 16 yaws, level but for four walls (tents 1.5 m high
/// and 0.8 m wide, rough on top: too steep at every heading) along x = -9, -3, 3 and 9, with
/// 1.2 m passages at y = +10, -10, +10, -10: a serpentine whose xy shortest path turns by
/// about 100 degrees in each passage.
mapping::TerrainMap serpentine_map(double half) {
  auto height = [](double x, double y) {
    const auto wall = [](double dx, double dy) {
      if (std::abs(dy) <= 0.6 || std::abs(dx) >= 0.4) return 0.0;
      return 3.75 * (0.4 - std::abs(dx)) + 0.05 * std::sin(40.0 * dx) * std::sin(40.0 * dy);
    };
    double h = 0.0;
    for (int w = 0; w < 4; ++w) h += wall(x + 9.0 - 6.0 * w, y - (w % 2 == 0 ? 10.0 : -10.0));
    return h;
  };
  const config::MappingConfig m = ridge_mapping(half);
  return mapping::TerrainMap(
      mapping::build_pose_map(test::sample_surface(height, half + 0.2, 0.05), m, 0, false),
      config::LimitsConfig{}, m.unknown_policy);
}

TEST(FrontEndSampling, TheGuideChainCrossesASerpentineWithAFractionOfTheBlindTreesSamples) {
  // Four walls with passages at alternate ends (issue 32): a blind tree must sample both narrow
  // passages with headings that cross, in turn; the guide chain joins curves along the xy shortest
  // path and grows small trees only where those curves do not reach (the turns in the passages).
  const mapping::TerrainMap map = serpentine_map(15.0);
  config::Config cfg;
  cfg.mapping = ridge_mapping(15.0);
  cfg.frontend.max_iterations = 40000;
  cfg.frontend.iterations_per_m = 0.0;
  cfg.frontend.time_limit_s = 300.0;
  const Pose2 start{-12.0, 0.0, 0.0}, goal{12.0, 0.0, 0.0};
  const double walls[4] = {-9.0, -3.0, 3.0, 9.0}, passages[4] = {10.0, -10.0, 10.0, -10.0};
  long long samples[2] = {0, 0};
  int ok[2] = {0, 0};
  for (int chain = 0; chain < 2; ++chain) {
    cfg.frontend.guide_bias = chain ? 0.5 : 0.0;  // blind: no guide at all
    cfg.frontend.guide_after = 0.0;  // the chain first (the default tries the tree for 2 %)
    const auto fe = make_front_end(config::front_end_options(cfg), map);
    const PoseChecker checker(map, cfg.frontend.occupancy, cfg.frontend.require_standstill);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const FrontEndResult r = fe->plan(start, goal, seed);
      samples[chain] += r.iterations;  // the chain's: its local trees' (a failure: all)
      if (r.status != PlanStatus::kOk) continue;
      ++ok[chain];
      EXPECT_EQ(first_invalid_pose(checker, r.path, 0.005), -1);
      EXPECT_NEAR(r.path.back().x, goal.x, 1e-9);
      EXPECT_NEAR(r.path.back().yaw, goal.yaw, 1e-9);
      // Through every passage.
      for (int w = 0; w < 4; ++w) {
        bool through = false;
        for (const Pose2& p : r.path)
          through =
              through || (std::abs(p.x - walls[w]) < 0.05 && std::abs(p.y - passages[w]) < 0.6);
        EXPECT_TRUE(through) << "wall " << w << ", seed " << seed << ", chain " << chain;
      }
    }
  }
  std::printf("serpentine, 3 seeds: blind tree %d ok in %lld samples, guide chain %d ok in %lld\n",
              ok[0], samples[0], ok[1], samples[1]);
  EXPECT_EQ(ok[1], 3);
  EXPECT_LT(samples[1] * 10, samples[0]);  // measured 0 (no local tree) against 11 019
  EXPECT_LE(samples[1], 3000);             // at most a small local tree per seed
}

TEST(GuideChain, JoinsTheFarthestReachableStationsAndAsksForARepairWhereNoneIs) {
  // A straight guide along y = 0 from x = 0 to 20: curves join poses at most 3 m apart, and
  // none ends in 8 < x < 9 (a stretch where only a search finds a way).
  const std::vector<std::array<double, 2>> guide{{0.0, 0.0}, {20.0, 0.0}};
  const Pose2 start{0.0, 0.0, 0.0}, goal{20.0, 0.0, 0.0};
  const auto valid = [](const Pose2& p) { return !(p.x > 8.0 && p.x < 9.0); };
  const auto joinable = [](const Pose2& p, const Pose2& q) {
    return q.x > p.x && q.x - p.x <= 3.0 + 1e-9 && !(p.x < 9.0 && q.x > 8.0);
  };
  std::vector<std::pair<Pose2, Pose2>> asked;
  const auto repair = [&](const Pose2& p, const Pose2& q) {
    asked.emplace_back(p, q);
    return std::vector<Pose2>{{(p.x + q.x) / 2.0, 0.3, 0.0}, q};
  };
  const GuideChain c = chain_along_guide(guide, start, goal, 0.5, 12.0, valid, joinable, repair);
  ASSERT_GE(c.poses.size(), 2u);
  EXPECT_EQ(c.poses.front().x, 0.0);
  EXPECT_EQ(c.poses.back().x, goal.x);
  EXPECT_EQ(c.poses.back().yaw, goal.yaw);
  for (std::size_t k = 1; k < c.poses.size(); ++k) {
    const bool repaired = c.poses[k].y != 0.0 || (c.poses[k - 1].y != 0.0);
    if (!repaired) {
      EXPECT_TRUE(joinable(c.poses[k - 1], c.poses[k])) << k;
    }
  }
  // 0 -> 3 -> 6 -> 8 (the last station before the gap), then one repair from 8 to the station
  // 4 m on.
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(c.repairs, 1);
  EXPECT_NEAR(asked[0].first.x, 8.0, 1e-9);
  EXPECT_NEAR(asked[0].second.x, 12.0, 1e-9);
  EXPECT_NEAR(c.poses[1].x, 3.0, 1e-9);

  // Without a repair the chain gives up there and says where.
  const GuideChain none =
      chain_along_guide(guide, start, goal, 0.5, 12.0, valid, joinable,
                        [](const Pose2&, const Pose2&) { return std::vector<Pose2>{}; });
  EXPECT_TRUE(none.poses.empty());
  EXPECT_NEAR(none.stuck_at_m, 8.0, 1e-9);
  EXPECT_EQ(none.repairs_failed, 4);  // two targets at 4 m and two at 8 m
}

TEST(XyGuide, TheShortestPathGoesThroughThePassageAndNoneExistsWithout) {
  for (const bool passage : {true, false}) {
    const mapping::TerrainMap map = ridge_map(5.0, passage ? 2.0 : std::nan(""));
    const XyGuide g =
        xy_guide(map, {-3.0, -3.0, 0.0}, {3.0, -3.0, 0.0}, {-5, 5, -5, 5}, 0.25, 1000000);
    if (!passage) {
      EXPECT_TRUE(g.points.empty());
      EXPECT_GT(g.expansions, 700);  // the left half (about 800 of 1 600 nodes), then none left
      continue;
    }
    ASSERT_GE(g.points.size(), 2u);
    EXPECT_EQ(g.points.front()[0], -3.0);
    EXPECT_EQ(g.points.back()[0], 3.0);
    double length = 0.0;
    bool through = false;
    for (std::size_t k = 1; k < g.points.size(); ++k) {
      length +=
          std::hypot(g.points[k][0] - g.points[k - 1][0], g.points[k][1] - g.points[k - 1][1]);
      if ((g.points[k - 1][0] < 0.0) != (g.points[k][0] < 0.0))
        through = std::abs(g.points[k][1] - 2.0) < 0.6;
    }
    EXPECT_TRUE(through);
    // Via the passage: at least the two straight legs to it, at most a lattice detour more.
    const double legs = 2.0 * std::hypot(3.0, 5.0);
    EXPECT_GE(length, legs - 0.3);
    EXPECT_LE(length, 1.1 * legs);
  }
}

TEST(FrontEndSampling, AValidShortestCurveIsThePathWithoutATree) {
  // Open flat ground: the shortest curve from start to goal is valid, so it is the path (no
  // RRT* iteration) and its length is the curve's; with frontend.direct_curve off the tree is
  // grown and its shortcut path is no shorter.
  const mapping::TerrainMap map = test::plane_map(0.0, 2.0);
  config::Config cfg;
  const Pose2 start{-1.0, -0.5, 0.3}, goal{1.0, 0.6, -0.4};
  for (const auto space : {config::StateSpaceKind::kDubins, config::StateSpaceKind::kReedsShepp}) {
    cfg.frontend.state_space = space;
    cfg.frontend.direct_curve = true;
    const FrontEndResult direct =
        make_front_end(config::front_end_options(cfg), map)->plan(start, goal, 3);
    cfg.frontend.direct_curve = false;
    const FrontEndResult tree =
        make_front_end(config::front_end_options(cfg), map)->plan(start, goal, 3);
    ASSERT_EQ(direct.status, PlanStatus::kOk) << direct.message;
    ASSERT_EQ(tree.status, PlanStatus::kOk) << tree.message;
    EXPECT_EQ(direct.iterations, 0);
    EXPECT_GT(tree.iterations, 0);
    EXPECT_LE(direct.length_m, tree.length_m + 1e-9);
    EXPECT_NEAR(direct.length_m, path_length(direct.path), 0.02 * direct.length_m);
    EXPECT_DOUBLE_EQ(direct.path.back().x, goal.x);
  }
}

TEST(ReedsShepp, HybridAStarRefusesItInTheConfiguration) {
  config::Config cfg;
  cfg.frontend.planner = config::FrontEndKind::kHybridAStar;
  cfg.frontend.state_space = config::StateSpaceKind::kReedsShepp;
  try {
    config::validate(cfg);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frontend.state_space"), std::string::npos) << e.what();
  }
}

TEST(SplitAtCusps, DirectionsCuspsAndContinuousYaw) {
  // Heading pi (written as +-pi alternately), forward 1 m along -x, then reversing 0.5 m back
  // along +x with the same heading.
  Path path;
  for (int i = 0; i <= 100; ++i) path.push_back({-0.01 * i, 0.0, i % 2 ? -kPi + 1e-4 : kPi - 1e-4});
  for (int i = 1; i <= 50; ++i) path.push_back({-1.0 + 0.01 * i, 0.0, kPi - 1e-4});
  const auto seg = split_at_cusps(path);
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_EQ(seg[0].direction, 1);
  EXPECT_EQ(seg[1].direction, -1);
  EXPECT_EQ(seg[0].poses.size(), 101u);
  EXPECT_EQ(seg[1].poses.size(), 51u);
  EXPECT_DOUBLE_EQ(seg[0].poses.back().x, -1.0);  // the cusp ends one and starts the other
  EXPECT_DOUBLE_EQ(seg[1].poses.front().x, -1.0);
  for (const auto& s : seg)
    for (const Pose2& q : s.poses) EXPECT_NEAR(q.yaw, kPi - 1e-4, 3e-4);  // unwrapped, no 2 pi jump
  // A 3 cm step back inside a forward stretch is a nudge, not a manoeuvre.
  Path wiggle;
  for (int i = 0; i <= 50; ++i) wiggle.push_back({0.01 * i, 0.0, 0.0});
  wiggle.push_back({0.5 - 0.03, 0.0, 0.0});
  for (int i = 1; i <= 50; ++i) wiggle.push_back({0.5 + 0.01 * i, 0.0, 0.0});
  const auto one = split_at_cusps(wiggle);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].direction, 1);
  EXPECT_EQ(one[0].poses.size(), wiggle.size());
}

TEST(InitialGuess, ReverseSegmentsPointAgainstTheHeadingAndStopAtCusps) {
  Path path;  // heading 0: forward to x = 1, then reverse to x = 0.4
  for (int i = 0; i <= 100; ++i) path.push_back({0.01 * i, 0.0, 0.0});
  for (int i = 1; i <= 60; ++i) path.push_back({1.0 - 0.01 * i, 0.0, 0.0});
  config::BackendConfig be;
  const auto g = make_initial_guesses(path, be, config::LimitsConfig{});
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].direction, 1);
  EXPECT_EQ(g[1].direction, -1);
  EXPECT_NEAR(g[0].start_velocity.x(), 0.05, 1e-12);
  EXPECT_EQ(g[0].goal_velocity.norm(), 0.0);  // stops at the cusp
  EXPECT_EQ(g[1].start_velocity.norm(), 0.0);
  EXPECT_NEAR(g[1].goal_velocity.x(), -0.05, 1e-12);  // still reversing at the goal
  EXPECT_NEAR(g[0].length_m, 1.0, 1e-9);
  EXPECT_NEAR(g[1].length_m, 0.6, 1e-9);
  EXPECT_DOUBLE_EQ(g[1].xy.front().x(), 1.0);
  EXPECT_DOUBLE_EQ(g[1].xy.back().x(), 0.4);
  // Towards the cusp the waypoints close up as a robot that brakes to rest would be spaced in
  // equal time steps (the first stretch stops at its end, the second starts from rest).
  const auto gap = [](const InitialGuess& q, std::size_t i) {
    return std::abs(q.xy[i + 1].x() - q.xy[i].x());
  };
  const std::size_t m0 = g[0].xy.size() - 1, m1 = g[1].xy.size() - 1;
  EXPECT_LT(gap(g[0], m0 - 1), 0.5 * gap(g[0], 0));
  EXPECT_LT(gap(g[1], 0), 0.5 * gap(g[1], m1 - 1));
  for (std::size_t i = 0; i + 1 < g[0].xy.size(); ++i)
    EXPECT_GT(g[0].xy[i + 1].x(), g[0].xy[i].x());
  // A forward path gives exactly the single guess, its waypoints uniform in arc length.
  path.resize(101);
  const auto f = make_initial_guesses(path, be, config::LimitsConfig{});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].goal_velocity.x(), 0.05, 1e-12);
  for (std::size_t i = 0; i + 1 < f[0].xy.size(); ++i)
    EXPECT_NEAR(gap(f[0], i), gap(f[0], 0), 1e-9);
}

TEST(InitialGuess, WaypointsByArcLengthAndUnwrappedYaw) {
  // A straight 3 m path heading just below pi, whose wrapped yaw alternates sign.
  Path path;
  for (int i = 0; i <= 300; ++i) {
    const double yaw = (i % 2 == 0) ? kPi - 1e-3 : -kPi + 1e-3;
    path.push_back({-0.01 * i, 0.0, yaw});
  }
  config::BackendConfig be;
  const InitialGuess g = make_initial_guess(path, be);
  EXPECT_EQ(g.xy_pieces(), 10);
  EXPECT_EQ(g.yaw_pieces(), 20);
  EXPECT_NEAR(g.length_m, 3.0, 1e-9);
  EXPECT_NEAR(g.total_time_s, 1.2 * 3.0 / 0.5, 1e-9);
  for (int i = 0; i <= 10; ++i) EXPECT_NEAR(g.xy[i].x(), -0.3 * i, 1e-9);
  for (double y : g.yaw) EXPECT_NEAR(y, kPi - 1e-3, 2.1e-3);  // unwrapped: no 2 pi jumps
  EXPECT_NEAR(g.start_velocity.x(), -0.05, 1e-4);
  EXPECT_NEAR(g.goal_velocity.norm(), 0.05, 1e-12);
}

}  // namespace
}  // namespace uneven::frontend

// OMPL's own Dubins space as the oracle for ours (same definition of the shortest path).
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>

#include "uneven/core/random.hpp"
#include "uneven/frontend/dubins.hpp"

namespace uneven::frontend {
namespace {

TEST(Dubins, LengthsMatchOmplAndEndpointsAreExact) {
  const double radius = 0.476;
  auto space = std::make_shared<ompl::base::DubinsStateSpace>(radius);
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a(space), b(space);
  Rng rng(2024);
  for (int i = 0; i < 20000; ++i) {
    const Pose2 p{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    Pose2 q{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    if (i % 4 == 0)
      q = {p.x + rng.uniform(-0.3, 0.3), p.y + rng.uniform(-0.3, 0.3), q.yaw};  // close poses
    a->setXY(p.x, p.y);
    a->setYaw(p.yaw);
    b->setXY(q.x, q.y);
    b->setYaw(q.yaw);
    const DubinsPath path(p, q, radius);
    ASSERT_NEAR(path.length(), space->distance(a.get(), b.get()), 1e-6) << i;
    const Pose2 end = path.at(path.length());
    ASSERT_NEAR(end.x, q.x, 1e-9) << i;
    ASSERT_NEAR(end.y, q.y, 1e-9) << i;
    ASSERT_NEAR(std::cos(end.yaw), std::cos(q.yaw), 1e-9) << i;
    ASSERT_NEAR(std::sin(end.yaw), std::sin(q.yaw), 1e-9) << i;
    ASSERT_GE(path.length(), std::hypot(q.x - p.x, q.y - p.y) - 1e-12);
  }
}

TEST(Dubins, KnownCases) {
  // Straight ahead: the length is the distance.
  EXPECT_NEAR(dubins_length({0, 0, 0}, {2, 0, 0}, 1.0), 2.0, 1e-12);
  // A U-turn to the parallel lane 2R to the left: a half circle.
  EXPECT_NEAR(dubins_length({0, 0, 0}, {0, 2, kPi}, 1.0), kPi, 1e-9);
  // The same pose: zero.
  EXPECT_NEAR(dubins_length({1, 1, 0.3}, {1, 1, 0.3}, 0.5), 0.0, 1e-12);
  // The curvature never exceeds 1 / R along a sampled path.
  const DubinsPath p({0, 0, 0}, {0.3, -0.2, 2.5}, 0.5);
  Pose2 prev = p.at(0.0);
  for (int i = 1; i <= 1000; ++i) {
    const Pose2 cur = p.at(p.length() * i / 1000);
    const double ds = std::hypot(cur.x - prev.x, cur.y - prev.y);
    if (ds > 1e-9) {
      EXPECT_LE(std::abs(wrap_angle(cur.yaw - prev.yaw)) / ds, 2.0 + 1e-3);
    }
    prev = cur;
  }
}

}  // namespace
}  // namespace uneven::frontend
