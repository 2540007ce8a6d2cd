#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "uneven/backend/minco.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/trajectory.hpp"

namespace uneven::backend {
namespace {

struct MincoCase {
  Minco minco;
  Eigen::MatrixXd head, tail, inner;
  Eigen::VectorXd t;
};

MincoCase make_setup(int pieces, int dims, std::uint64_t seed) {
  Rng rng(seed);
  MincoCase s;
  s.head = Eigen::MatrixXd(3, dims);
  s.tail = Eigen::MatrixXd(3, dims);
  s.inner = Eigen::MatrixXd(dims, pieces - 1);
  s.t = Eigen::VectorXd(pieces);
  for (int d = 0; d < dims; ++d) {
    for (int r = 0; r < 3; ++r) {
      s.head(r, d) = rng.uniform(-1, 1);
      s.tail(r, d) = rng.uniform(-1, 1);
    }
    for (int i = 0; i < pieces - 1; ++i) s.inner(d, i) = rng.uniform(-2, 2);
  }
  for (int i = 0; i < pieces; ++i) s.t[i] = rng.uniform(0.3, 1.5);
  s.minco.set_conditions(s.head, s.tail, pieces);
  s.minco.set_parameters(s.inner, s.t);
  return s;
}

PiecewiseQuintic as_poly(const Minco& m) { return {m.durations(), m.coeffs()}; }

TEST(Minco, InterpolatesWithC4JoinsAndBoundaryConditions) {
  const MincoCase s = make_setup(7, 2, 1);
  const PiecewiseQuintic p = as_poly(s.minco);
  for (int order = 0; order < 3; ++order) {
    EXPECT_LT((p.eval(0.0, order) - s.head.row(order).transpose()).norm(), 1e-9) << order;
    EXPECT_LT((p.eval(p.total_duration(), order) - s.tail.row(order).transpose()).norm(), 1e-8)
        << order;
  }
  double t = 0.0;
  for (int i = 0; i < 6; ++i) {
    t += s.t[i];
    EXPECT_LT((p.eval(t, 0) - s.inner.col(i)).norm(), 1e-9);
    for (int order = 0; order <= 4; ++order) {
      const double e = 1e-7;
      // Left and right limits agree at the join.
      EXPECT_NEAR((p.eval(t - e, order) - p.eval(t + e, order)).norm(), 0.0,
                  1e-4 * (1 + order * order))
          << "join " << i << " order " << order;
    }
  }
}

TEST(QuinticCursor, AgreesWithEvalForwardBackwardAndAtTheJoins) {
  const MincoCase s = make_setup(40, 2, 3);
  const PiecewiseQuintic p = as_poly(s.minco);
  const double total = p.total_duration();
  QuinticCursor cursor(p);
  // Orders 0-4 are continuous (C^4 joins); the fifth derivative jumps at a join, whose time
  // either piece may claim by rounding.
  const auto check = [&](double t, int max_order = 5) {
    cursor.seek(t);
    for (int order = 0; order <= max_order; ++order) {
      const Eigen::VectorXd e = p.eval(t, order);
      for (int c = 0; c < p.channels(); ++c)
        EXPECT_NEAR(cursor.value(order, c), e[c], 1e-9 * (1.0 + std::abs(e[c])))
            << "t " << t << " order " << order << " channel " << c;
    }
  };
  for (int i = 0; i <= 2000; ++i) check(total * i / 2000.0);  // forward, as resampling does
  Rng rng(4);
  for (int i = 0; i < 300; ++i) check(rng.uniform(-1.0, total + 1.0));  // any order, clamped
  double join = 0.0;
  for (int i = 0; i < p.pieces(); ++i) {
    join += p.durations[i];
    check(join, 4);
  }
}

/// A cost on the coefficients with a known gradient: jerk energy plus sum of w . c.
double cost(const MincoCase& base, const Eigen::MatrixXd& inner, const Eigen::VectorXd& t,
            const Eigen::MatrixXd& w, Eigen::MatrixXd* gd_inner, Eigen::VectorXd* gd_t) {
  Minco m = base.minco;
  m.set_parameters(inner, t);
  Eigen::MatrixXd gd_c = Eigen::MatrixXd::Zero(m.coeffs().rows(), m.coeffs().cols());
  Eigen::VectorXd gt = Eigen::VectorXd::Zero(t.size());
  const double e = m.jerk_energy(0.7, gd_c, gt);
  const double lin = (w.array() * m.coeffs().array()).sum();
  if (gd_inner) {
    gd_c += w;
    m.propagate(gd_c, gt, *gd_inner);
    *gd_t = gt;
  }
  return 0.7 * e + lin;
}

TEST(Minco, GradientsMatchFiniteDifferences) {
  const MincoCase s = make_setup(6, 2, 3);
  Rng rng(9);
  Eigen::MatrixXd w(s.minco.coeffs().rows(), 2);
  for (int i = 0; i < w.rows(); ++i)
    for (int d = 0; d < 2; ++d) w(i, d) = rng.uniform(-1, 1);
  Eigen::MatrixXd gq;
  Eigen::VectorXd gt;
  cost(s, s.inner, s.t, w, &gq, &gt);
  // The cost as a function of the waypoints (column-major) and of the durations.
  const std::vector<double> q(s.inner.data(), s.inner.data() + s.inner.size());
  const std::vector<double> t(s.t.data(), s.t.data() + s.t.size());
  auto of_waypoints = [&](const std::vector<double>& v) {
    return cost(s, Eigen::Map<const Eigen::MatrixXd>(v.data(), s.inner.rows(), s.inner.cols()), s.t,
                w, nullptr, nullptr);
  };
  auto of_durations = [&](const std::vector<double>& v) {
    return cost(s, s.inner, Eigen::Map<const Eigen::VectorXd>(v.data(), s.t.size()), w, nullptr,
                nullptr);
  };
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double fd = test::central_difference(of_waypoints, q, i)[0];
    EXPECT_NEAR(gq.data()[i], fd, test::fd_tolerance(fd, 1e-5)) << "waypoint entry " << i;
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double fd = test::central_difference(of_durations, t, i)[0];
    EXPECT_NEAR(gt[static_cast<Eigen::Index>(i)], fd, test::fd_tolerance(fd, 1e-5))
        << "duration " << i;
  }
}

TEST(Minco, SensitivitiesMatchFiniteDifferences) {
  MincoCase s = make_setup(5, 1, 4);
  const double h = 1e-6;
  Eigen::MatrixXd all;
  s.minco.waypoint_sensitivities(all);
  ASSERT_EQ(all.cols(), 4);
  for (int i = 0; i < 4; ++i) {
    const Eigen::MatrixXd sens = all.col(i);
    Minco p = s.minco, m = s.minco;
    Eigen::MatrixXd ip = s.inner, im = s.inner;
    ip(0, i) += h;
    im(0, i) -= h;
    p.set_parameters(ip, s.t);
    m.set_parameters(im, s.t);
    EXPECT_LT(((p.coeffs() - m.coeffs()) / (2 * h) - sens).norm(), 1e-5);
  }
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(5, 0.8);
  s.minco.set_parameters(s.inner, uniform);
  const Eigen::MatrixXd st = s.minco.uniform_time_sensitivity();
  Minco p = s.minco, m = s.minco;
  p.set_parameters(s.inner, Eigen::VectorXd::Constant(5, (4.0 + h) / 5));
  m.set_parameters(s.inner, Eigen::VectorXd::Constant(5, (4.0 - h) / 5));
  EXPECT_LT(((p.coeffs() - m.coeffs()) / (2 * h) - st).norm(), 1e-4 * std::max(1.0, st.norm()));
}

TEST(Minco, UniformDurationsSolvedFromTheUnitMatrixAgreeWithTheirOwnFactorisation) {
  // Uniform durations use A(1), factored once, scaled by h; one duration one ulp longer takes
  // the general path (its own matrix factored). Coefficients, the waypoint and duration gradient
  // of a cost and both sensitivities agree to rounding, for pieces of 0.05 s to 3 s.
  for (const double h : {0.05, 0.37, 3.0}) {
    MincoCase s = make_setup(9, 2, 11);
    const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(9, h);
    Eigen::VectorXd general = uniform;
    general[4] = std::nextafter(h, 1e9);
    Minco a = s.minco, b = s.minco;
    a.set_parameters(s.inner, uniform);
    b.set_parameters(s.inner, general);
    const double scale = b.coeffs().cwiseAbs().maxCoeff();
    EXPECT_LT((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(), 1e-9 * scale) << "h " << h;
    Rng rng(5);
    Eigen::MatrixXd w(a.coeffs().rows(), 2);
    for (int i = 0; i < w.rows(); ++i)
      for (int d = 0; d < 2; ++d) w(i, d) = rng.uniform(-1, 1);
    Eigen::MatrixXd gq_a, gq_b;
    Eigen::VectorXd gt_a, gt_b;
    const double fa = cost(s, s.inner, uniform, w, &gq_a, &gt_a);
    const double fb = cost(s, s.inner, general, w, &gq_b, &gt_b);
    EXPECT_NEAR(fa, fb, 1e-9 * std::abs(fb)) << "h " << h;
    EXPECT_LT((gq_a - gq_b).norm(), 1e-8 * std::max(1.0, gq_b.norm())) << "h " << h;
    EXPECT_LT((gt_a - gt_b).norm(), 1e-8 * std::max(1.0, gt_b.norm())) << "h " << h;
    Eigen::MatrixXd sens_a, sens_b;
    a.waypoint_sensitivities(sens_a);
    b.waypoint_sensitivities(sens_b);
    EXPECT_LT((sens_a - sens_b).norm(), 1e-9 * std::max(1.0, sens_b.norm())) << "h " << h;
  }
}

TEST(Minco, StraightLineHasZeroJerkOnlyWhenConsistent) {
  // Waypoints on a line traversed at constant speed with matching boundary velocity: the
  // minimum-jerk curve is the line itself, so the jerk energy vanishes.
  Minco m;
  Eigen::MatrixXd head(3, 1), tail(3, 1), inner(1, 3);
  head << 0, 1, 0;
  tail << 4, 1, 0;
  inner << 1, 2, 3;
  m.set_conditions(head, tail, 4);
  m.set_parameters(inner, Eigen::VectorXd::Constant(4, 1.0));
  Eigen::MatrixXd gd_c = Eigen::MatrixXd::Zero(24, 1);
  Eigen::VectorXd gd_t = Eigen::VectorXd::Zero(4);
  EXPECT_NEAR(m.jerk_energy(1.0, gd_c, gd_t), 0.0, 1e-18);
}

}  // namespace
}  // namespace uneven::backend
