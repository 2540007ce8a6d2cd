// The MPC's QP (issue 33): the condensed Hessian and gradient, the Riccati minimiser and the dual
// active-set solver, each against an oracle of its own (a rollout of the cost, finite
// differences, an enumeration of active sets).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "uneven/tracking/dense_qp.hpp"
#include "uneven/tracking/mpc_qp.hpp"

namespace uneven::tracking {
namespace {

struct Problem {
  std::vector<PredictionStep> steps;
  Eigen::Vector3d e0;
  MpcWeights w;
  Eigen::VectorXd d;
};

/// Error dynamics of a bicycle along a curving reference, with made-up residuals.
Problem make_problem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Problem p;
  p.e0 << 0.05 * uni(rng), 0.05 * uni(rng), 0.1 * uni(rng);
  p.w.q << 100, 100, 2;
  p.w.r << 0.01, 0.01;
  p.w.rd << 0.01, 100;
  p.d.resize(2 * n);
  const double dt = 0.02, L = 0.6;
  Eigen::Vector3d e = p.e0;
  for (int k = 0; k < n; ++k) {
    const double v = 0.5 + 0.3 * uni(rng), yaw = 0.1 * k + uni(rng), steer = 0.3 * uni(rng);
    PredictionStep s;
    s.a02 = -v * std::sin(yaw) * dt;
    s.a12 = v * std::cos(yaw) * dt;
    s.b << std::cos(yaw) * dt, 0, std::sin(yaw) * dt, 0, std::tan(steer) / L * dt,
        v / (L * std::cos(steer) * std::cos(steer)) * dt;
    s.c << 1e-4 * uni(rng), 1e-4 * uni(rng), 1e-3 * uni(rng);
    e = s.a() * e + s.c;
    s.free = e;
    p.steps.push_back(s);
    p.d[2 * k] = 0.05 * uni(rng);
    p.d[2 * k + 1] = 0.02 * uni(rng);
  }
  return p;
}

/// The MPC's cost by simulating the error dynamics (mpc_qp.hpp's definition), independent of
/// the condensed form and of the recursion.
double rollout_cost(const Problem& p, const Eigen::VectorXd& u) {
  Eigen::Vector3d e = p.e0;
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();
  double cost = 0.0;
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    const Eigen::Vector2d uk = u.segment<2>(2 * static_cast<int>(k));
    e = p.steps[k].a() * e + p.steps[k].b * uk + p.steps[k].c;
    const Eigen::Vector2d change = uk - prev + p.d.segment<2>(2 * static_cast<int>(k));
    cost += e.dot(p.w.q.cwiseProduct(e)) + uk.dot(p.w.r.cwiseProduct(uk)) +
            change.dot(p.w.rd.cwiseProduct(change));
    prev = uk;
  }
  return cost;
}

TEST(MpcQp, TheCondensedQpIsTheRolloutsCostAndGradient) {
  const Problem p = make_problem(30, 7);
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  condense_qp(p.steps, p.w, p.d, h, g);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const double c0 = rollout_cost(p, Eigen::VectorXd::Zero(60));
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd u(60);
    for (int i = 0; i < 60; ++i) u[i] = 0.1 * normal(rng);
    // A quadratic: exact up to rounding for any u.
    const double quadratic = u.dot(h * u) + 2.0 * g.dot(u);
    EXPECT_NEAR(rollout_cost(p, u) - c0, quadratic, 1e-9 * std::max(1.0, std::abs(quadratic)));
    // Central differences of the rollout against the gradient 2 (h u + g).
    const Eigen::VectorXd grad = 2.0 * (h * u + g);
    for (int i = 0; i < 60; i += 7) {
      Eigen::VectorXd up = u, um = u;
      up[i] += 1e-6;
      um[i] -= 1e-6;
      const double fd = (rollout_cost(p, up) - rollout_cost(p, um)) / 2e-6;
      EXPECT_NEAR(fd, grad[i], 1e-5 * std::max(1.0, std::abs(grad[i]))) << i;
    }
  }
  EXPECT_LT((h - h.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * h.lpNorm<Eigen::Infinity>());
}

TEST(MpcQp, TheRiccatiMinimiserIsTheCondensedOnesAndTheRolloutIsFlatThere) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Problem p = make_problem(30, seed);
    Eigen::VectorXd u;
    riccati_minimiser(p.steps, p.e0, p.w, p.d, u);
    Eigen::MatrixXd h;
    Eigen::VectorXd g;
    condense_qp(p.steps, p.w, p.d, h, g);
    const Eigen::VectorXd dense = h.llt().solve(-g);
    EXPECT_LT((u - dense).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, dense.norm())) << seed;
    for (int i = 0; i < 60; ++i) {
      Eigen::VectorXd up = u, um = u;
      up[i] += 1e-5;
      um[i] -= 1e-5;
      const double fd = (rollout_cost(p, up) - rollout_cost(p, um)) / 2e-5;
      EXPECT_NEAR(fd, 0.0, 1e-6) << seed << " " << i;
    }
  }
}

/// 1/2 x' hess x + a' x.
double objective(const Eigen::MatrixXd& hess, const Eigen::VectorXd& a, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(hess * x) + a.dot(x);
}

double row_value(const SparseRow& r, const Eigen::VectorXd& x) {
  return r.c0 * x[r.i0] + (r.i1 >= 0 ? r.c1 * x[r.i1] : 0.0);
}

bool feasible(const std::vector<SparseRow>& rows, const Eigen::VectorXd& x, double tol) {
  for (const SparseRow& r : rows) {
    const double v = row_value(r, x);
    if (v < r.lower - tol || v > r.upper + tol) return false;
  }
  return true;
}

/// The exact minimiser by enumeration: every assignment of each row to free, at its lower or at
/// its upper bound; the equality-constrained minimiser of each (KKT system), kept when feasible;
/// the best of those.
Eigen::VectorXd enumerate_minimiser(const Eigen::MatrixXd& hess, const Eigen::VectorXd& a,
                                    const std::vector<SparseRow>& rows) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(rows.size());
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  int combos = 1;
  for (int i = 0; i < m; ++i) combos *= 3;
  for (int code = 0; code < combos; ++code) {
    std::vector<int> act;
    std::vector<double> val;
    for (int i = 0, c = code; i < m; ++i, c /= 3)
      if (c % 3) {
        act.push_back(i);
        val.push_back(c % 3 == 1 ? rows[static_cast<std::size_t>(i)].lower
                                 : rows[static_cast<std::size_t>(i)].upper);
      }
    const int k = static_cast<int>(act.size());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = hess;
    rhs.head(n) = -a;
    for (int j = 0; j < k; ++j) {
      const SparseRow& r = rows[static_cast<std::size_t>(act[static_cast<std::size_t>(j)])];
      kkt(n + j, r.i0) = kkt(r.i0, n + j) = r.c0;
      if (r.i1 >= 0) kkt(n + j, r.i1) = kkt(r.i1, n + j) = r.c1;
      rhs[n + j] = val[static_cast<std::size_t>(j)];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    if (!feasible(rows, x, 1e-9)) continue;
    const double f = objective(hess, a, x);
    if (f < best) {
      best = f;
      best_x = x;
    }
  }
  return best_x;
}

/// A random positive definite hess and the MPC's kind of rows: a box on each variable and a bound
/// on the change x_i - x_{i-2}.
void random_qp(int n, unsigned seed, Eigen::MatrixXd& hess, Eigen::VectorXd& a,
               std::vector<SparseRow>& rows) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
  hess = m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  a.resize(n);
  for (int i = 0; i < n; ++i) a[i] = 3.0 * normal(rng);
  rows.clear();
  for (int i = 0; i < n; ++i) {
    SparseRow box;
    box.i0 = i;
    box.lower = -0.5 - 0.3 * std::abs(normal(rng));
    box.upper = 0.5 + 0.3 * std::abs(normal(rng));
    rows.push_back(box);
  }
  for (int i = 2; i < n; ++i) {
    SparseRow change;
    change.i0 = i;
    change.i1 = i - 2;
    change.c1 = -1.0;
    change.lower = -0.2;
    change.upper = 0.3;
    rows.push_back(change);
  }
}

TEST(DenseQp, TheDualActiveSetMinimiserIsTheEnumeratedOne) {
  int constrained = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Eigen::MatrixXd hess;
    Eigen::VectorXd a;
    std::vector<SparseRow> rows;
    random_qp(4, seed, hess, a, rows);  // 4 box rows + 2 change rows: 729 active sets
    const Eigen::LLT<Eigen::MatrixXd> llt(hess);
    DenseQp qp;
    Eigen::VectorXd x;
    const DenseQpResult res = qp.solve(llt, a, rows, x, 100);
    ASSERT_TRUE(res.solved) << seed;
    const Eigen::VectorXd best = enumerate_minimiser(hess, a, rows);
    ASSERT_EQ(best.size(), 4);
    EXPECT_LT((x - best).lpNorm<Eigen::Infinity>(), 1e-8) << seed;
    EXPECT_TRUE(feasible(rows, x, 1e-9)) << seed;
    constrained += res.active > 0;
  }
  EXPECT_GE(constrained, 8);  // the test exercises the active set, not only the free minimiser
}

TEST(DenseQp, OnSixtyVariablesNoFeasibleNeighbourIsLower) {
  // A convex QP's minimiser is below every feasible point: probe random feasible points around it.
  Eigen::MatrixXd hess;
  Eigen::VectorXd a;
  std::vector<SparseRow> rows;
  random_qp(60, 99, hess, a, rows);
  DenseQp qp;
  Eigen::VectorXd x;
  const DenseQpResult res = qp.solve(Eigen::LLT<Eigen::MatrixXd>(hess), a, rows, x, 400);
  ASSERT_TRUE(res.solved);
  EXPECT_GT(res.active, 5);
  EXPECT_TRUE(feasible(rows, x, 1e-9));
  const double f = objective(hess, a, x);
  // The feasible set is convex: the segment from x to any feasible z stays in it. Random z near
  // the origin (feasible: inside every box, changes within bounds), points along the segment.
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  int probed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd z(60);
    for (int i = 0; i < 60; ++i) z[i] = 0.05 * normal(rng);
    if (!feasible(rows, z, 0.0)) continue;
    for (const double t : {1e-4, 1e-2, 0.3, 1.0}) {
      const Eigen::VectorXd y = x + t * (z - x);
      ++probed;
      EXPECT_GE(objective(hess, a, y), f - 1e-10 * std::max(1.0, std::abs(f))) << trial << " " << t;
    }
  }
  EXPECT_GE(probed, 100);
}

TEST(DenseQp, ContradictoryRowsAreReportedNotSolved) {
  Eigen::MatrixXd hess = Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(3, 1.0);
  std::vector<SparseRow> rows(2);
  rows[0].i0 = 0;  // x0 >= 1
  rows[0].lower = 1.0;
  rows[0].upper = std::numeric_limits<double>::infinity();
  rows[1].i0 = 0;  // x0 <= 0
  rows[1].lower = -std::numeric_limits<double>::infinity();
  rows[1].upper = 0.0;
  DenseQp qp;
  Eigen::VectorXd x;
  EXPECT_FALSE(qp.solve(Eigen::LLT<Eigen::MatrixXd>(hess), a, rows, x, 50).solved);
}

}  // namespace
}  // namespace uneven::tracking
