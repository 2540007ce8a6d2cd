#include <gtest/gtest.h>

#include "backend_fixtures.hpp"
#include "problem.hpp"
#include "test_support.hpp"

namespace uneven::backend {
namespace {

class ProblemTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { map_ = new mapping::TerrainMap(test::hills_map()); }
  static void TearDownTestSuite() { delete map_; }
  static mapping::TerrainMap* map_;
};
mapping::TerrainMap* ProblemTest::map_ = nullptr;

std::vector<double> perturbed(const TrajectoryProblem& p, Rng& rng, double scale) {
  std::vector<double> x(p.initial_point().data(), p.initial_point().data() + p.dim());
  for (auto& v : x) v += rng.uniform(-scale, scale);
  return x;
}

/// A penalty at rho 3 with random equality multipliers in [-1, 1] and zero inequality ones.
Penalty random_penalty(const TrajectoryProblem& p, Rng& rng) {
  Penalty pen;
  pen.rho = 3.0;
  pen.lambda.assign(static_cast<std::size_t>(p.samples()), 0.0);
  pen.mu.assign(static_cast<std::size_t>(p.samples()) * kIneqCount, 0.0);
  for (auto& l : pen.lambda) l = rng.uniform(-1, 1);
  return pen;
}

/// Central differences of the augmented objective against its gradient.
void check_gradient(TrajectoryProblem& p, const std::vector<double>& x, const Penalty* pen) {
  std::vector<double> g(x.size());
  p.evaluate(x.data(), g.data(), pen);
  auto f = [&](const std::vector<double>& at) { return p.evaluate(at.data(), nullptr, pen); };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double fd = test::central_difference(f, x, i)[0];
    EXPECT_NEAR(g[i], fd, test::fd_tolerance(fd, 1e-4)) << "variable " << i << " of " << x.size();
  }
}

TEST_F(ProblemTest, TimeMapIsC1AndInvertible) {
  for (double t : {0.2, 0.9, 1.0, 1.7, 25.0})
    EXPECT_NEAR(time_from_tau(tau_from_time(t)), t, 1e-12);
  for (double tau : {-2.0, -1e-3, 0.0, 1e-3, 3.0}) {
    const double fd = test::central_difference(
        [](const std::vector<double>& t) { return time_from_tau(t[0]); }, {tau}, 0)[0];
    EXPECT_NEAR(dtime_dtau(tau), fd, 1e-6);
  }
}

TEST_F(ProblemTest, ObjectiveGradientMatchesFiniteDifferences) {
  for (const auto model : {config::TerrainModel::kFull, config::TerrainModel::kFlat}) {
    for (const auto rough : {config::RoughnessCost::kSigma, config::RoughnessCost::kSigmaSquared}) {
      config::Config cfg;
      cfg.backend.terrain_model = model;
      cfg.backend.roughness_cost = rough;
      cfg.backend.samples_per_piece = 6;
      const InitialGuess guess = frontend::make_initial_guess(test::s_path(), cfg.backend);
      const config::BackEndOptions options = config::back_end_options(cfg);
      TrajectoryProblem p(guess, *map_, options);
      Rng rng(7);
      check_gradient(p, perturbed(p, rng, 0.02), nullptr);
    }
  }
}

TEST_F(ProblemTest, AugmentedLagrangianGradientIncludingSwitchPoints) {
  config::Config cfg;
  cfg.backend.samples_per_piece = 6;
  // Tight limits so that many constraints are active.
  cfg.limits.v_max_mps = 0.15;
  cfg.limits.a_lat_mps2 = 0.3;
  const InitialGuess guess = frontend::make_initial_guess(test::s_path(), cfg.backend);
  const config::BackEndOptions options = config::back_end_options(cfg);
  TrajectoryProblem p(guess, *map_, options);
  Rng rng(8);
  const auto x = perturbed(p, rng, 0.02);
  Penalty pen = random_penalty(p, rng);
  p.evaluate(x.data(), nullptr, &pen);
  // Put some inequalities exactly at the penalty's switch point g + mu / rho = 0 (kink of
  // max(0, .)^2, which is C^1 there), others on either side.
  const auto g = p.inequality_values();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int mode = static_cast<int>(i % 3);
    pen.mu[i] = mode == 0 ? -pen.rho * g[i] : mode == 1 ? rng.uniform(0, 2) : 0.0;
  }
  int active = 0;
  for (double v : g) active += v > 0.0;
  EXPECT_GT(active, 0);
  check_gradient(p, x, &pen);
}

TEST_F(ProblemTest, AugmentedLagrangianGradientOnBothSidesOfACusp) {
  // The S-curve forward, then back along it in reverse: each segment starts or ends at rest,
  // where |v| -> 0 in the speed and curvature terms.
  config::Config cfg;
  cfg.backend.samples_per_piece = 6;
  Path path = test::s_path();
  const Path forward = path;
  for (auto it = forward.rbegin() + 1; it != forward.rend(); ++it) path.push_back(*it);
  const auto guesses = frontend::make_initial_guesses(path, cfg.backend, cfg.limits);
  ASSERT_EQ(guesses.size(), 2u);
  for (const InitialGuess& guess : guesses) {
    const config::BackEndOptions options = config::back_end_options(cfg);
    TrajectoryProblem p(guess, *map_, options);
    Rng rng(9);
    const auto x = perturbed(p, rng, 0.02);
    Penalty pen = random_penalty(p, rng);
    for (auto& m : pen.mu) m = rng.uniform(0, 2);
    check_gradient(p, x, &pen);
  }
}

TEST_F(ProblemTest, AggregatedConstraintsBoundEachPieceAndMatchFiniteDifferences) {
  config::Config cfg;
  cfg.backend.samples_per_piece = 6;
  cfg.limits.v_max_mps = 0.15;  // active constraints, so that the maxima move
  const InitialGuess guess = frontend::make_initial_guess(test::s_path(), cfg.backend);
  const config::BackEndOptions options = config::back_end_options(cfg);
  TrajectoryProblem p(guess, *map_, options);
  Rng rng(11);
  const auto x = perturbed(p, rng, 0.02);
  const double rho = 40.0;
  std::vector<double> v, jac;
  p.aggregate_constraints(x.data(), rho, v, jac);
  constexpr int kRows = TrajectoryProblem::kAggregateRows;
  const int n = p.dim(), ns = p.samples_per_piece();
  ASSERT_EQ(v.size(), static_cast<std::size_t>(p.pieces() * kRows));
  // Each inequality row lies within [max, max + ln(N) / rho] of its piece's sample values; the
  // equality row is the norm of the piece's side slips.
  p.evaluate(x.data(), nullptr, nullptr);
  const auto h = p.equality_values();
  const auto g = p.inequality_values();
  int active = 0;
  for (int i = 0; i < p.pieces(); ++i) {
    double squares = 0.0;
    for (int j = 0; j < ns; ++j)
      squares += h[static_cast<std::size_t>(i * ns + j)] * h[static_cast<std::size_t>(i * ns + j)];
    EXPECT_NEAR(v[static_cast<std::size_t>(i * kRows + kIneqCount)], std::sqrt(squares), 1e-15);
    for (int r = 0; r < kIneqCount; ++r) {
      double vmax = -HUGE_VAL;
      for (int j = 0; j < ns; ++j)
        vmax = std::max(vmax, g[static_cast<std::size_t>((i * ns + j) * kIneqCount + r)]);
      active += vmax > 0.0;
      const double a = v[static_cast<std::size_t>(i * kRows + r)];
      EXPECT_GE(a, vmax - 1e-12) << "piece " << i << " row " << r;
      EXPECT_LE(a, vmax + std::log(ns) / rho + 1e-12) << "piece " << i << " row " << r;
    }
  }
  EXPECT_GT(active, 0);
  auto rows = [&](const std::vector<double>& at) {
    std::vector<double> values, unused;
    p.aggregate_constraints(at.data(), rho, values, unused);
    return values;
  };
  for (int k = 0; k < n; ++k) {
    const auto fd = test::central_difference(rows, x, static_cast<std::size_t>(k));
    for (std::size_t r = 0; r < v.size(); ++r) {
      if (static_cast<int>(r % kRows) == kBounds) continue;  // piecewise linear
      ASSERT_NEAR(jac[r * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)], fd[r],
                  test::fd_tolerance(fd[r], 1e-4))
          << "row " << r << " x " << k;
    }
  }
}

TEST_F(ProblemTest, EachJunctionIsOnePointWhoseTwoSamplesKeepTheirMultipliers) {
  // A junction of two x-y pieces is evaluated once for the last sample of one piece and the
  // first of the next: both record the trajectory's side slip there, the penalty counts both
  // with their own multipliers, and the residual is the one the recorded values give.
  config::Config cfg;
  cfg.backend.samples_per_piece = 6;
  cfg.limits.v_max_mps = 0.15;  // active inequalities
  const InitialGuess guess = frontend::make_initial_guess(test::s_path(), cfg.backend);
  const config::BackEndOptions options = config::back_end_options(cfg);
  TrajectoryProblem p(guess, *map_, options);
  ASSERT_GE(p.pieces(), 3);
  Rng rng(13);
  const auto x = perturbed(p, rng, 0.02);
  Penalty pen = random_penalty(p, rng);
  for (auto& m : pen.mu) m = rng.uniform(0, 2);
  const double value = p.evaluate(x.data(), nullptr, &pen);
  const auto h = p.equality_values();
  const auto g = p.inequality_values();
  double penalty = 0.0, residual = 0.0;
  for (std::size_t s = 0; s < h.size(); ++s) {
    const double e = h[s] + pen.lambda[s] / pen.rho;
    penalty += 0.5 * pen.rho * e * e;
    residual = std::max(residual, std::abs(h[s]));
    for (std::size_t q = 0; q < kIneqCount; ++q) {
      const double mu = pen.mu[s * kIneqCount + q], v = g[s * kIneqCount + q];
      const double shifted = std::max(0.0, v + mu / pen.rho);
      penalty += 0.5 * pen.rho * shifted * shifted;
      residual = std::max(residual, std::abs(std::max(v, -mu / pen.rho)));
    }
  }
  EXPECT_NEAR(value - p.cost(), penalty, 1e-12 * std::max(1.0, penalty));
  EXPECT_EQ(p.last_residual(), residual);
  // The side slip at each junction, from the trajectory itself.
  const Trajectory traj = p.trajectory(x.data());
  const int ns = p.samples_per_piece();
  double t = 0.0;
  for (int i = 0; i + 1 < p.pieces(); ++i) {
    t += traj.xy.durations[i];
    const Eigen::VectorXd v = traj.xy.eval(t, 1);
    const double yaw = traj.yaw.eval(t, 0)[0];
    const double slip = v.x() * std::sin(yaw) - v.y() * std::cos(yaw);
    for (const int s : {(i + 1) * ns - 1, (i + 1) * ns})
      EXPECT_NEAR(h[static_cast<std::size_t>(s)], slip, 1e-9) << "junction " << i;
  }
}

}  // namespace
}  // namespace uneven::backend
