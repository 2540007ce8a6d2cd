#include "uneven/backend/minco.hpp"

#include <algorithm>
#include <cassert>

namespace uneven::backend {

void BandedLu::resize(int n, int lower, int upper) {
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  band_.assign(static_cast<std::size_t>((lower + upper + 1) * n), 0.0);
}

void BandedLu::set_zero() { std::fill(band_.begin(), band_.end(), 0.0); }

void BandedLu::factorize() {
  for (int k = 0; k < n_; ++k) {
    const int i_max = std::min(k + lower_, n_ - 1);
    const double pivot = at(k, k);
    assert(pivot != 0.0);
    for (int i = k + 1; i <= i_max; ++i)
      if (at(i, k) != 0.0) at(i, k) /= pivot;
    const int j_max = std::min(k + upper_, n_ - 1);
    for (int j = k + 1; j <= j_max; ++j) {
      const double u = at(k, j);
      if (u == 0.0) continue;
      for (int i = k + 1; i <= i_max; ++i)
        if (at(i, k) != 0.0) at(i, j) -= at(i, k) * u;
    }
  }
}

void BandedLu::solve(Eigen::MatrixXd& b) const {
  // Every column per band entry (one pass over the band), on raw column pointers rather than
  // Eigen row expressions of the column-major matrix.
  const int dims = static_cast<int>(b.cols());
  double* x = b.data();
  for (int j = 0; j < n_; ++j) {
    const int i_max = std::min(j + lower_, n_ - 1);
    for (int i = j + 1; i <= i_max; ++i) {
      const double a = at(i, j);
      if (a == 0.0) continue;
      for (int d = 0; d < dims; ++d) x[d * n_ + i] -= a * x[d * n_ + j];
    }
  }
  for (int j = n_ - 1; j >= 0; --j) {
    const double pivot = at(j, j);
    for (int d = 0; d < dims; ++d) x[d * n_ + j] /= pivot;
    const int i_min = std::max(0, j - upper_);
    for (int i = i_min; i < j; ++i) {
      const double a = at(i, j);
      if (a == 0.0) continue;
      for (int d = 0; d < dims; ++d) x[d * n_ + i] -= a * x[d * n_ + j];
    }
  }
}

void BandedLu::solve_column(double* x, int first) const {
  for (int j = first; j < n_; ++j) {
    const double xj = x[j];
    if (xj == 0.0) continue;
    const int i_max = std::min(j + lower_, n_ - 1);
    for (int i = j + 1; i <= i_max; ++i) x[i] -= at(i, j) * xj;
  }
  for (int j = n_ - 1; j >= 0; --j) {
    x[j] /= at(j, j);
    const double xj = x[j];
    if (xj == 0.0) continue;
    const int i_min = std::max(0, j - upper_);
    for (int i = i_min; i < j; ++i) x[i] -= at(i, j) * xj;
  }
}

void BandedLu::solve_transposed(Eigen::MatrixXd& b) const {
  // A^T = U^T L^T: forward with U^T, back with L^T; one pass over the band as in solve().
  const int dims = static_cast<int>(b.cols());
  double* x = b.data();
  for (int j = 0; j < n_; ++j) {
    const double pivot = at(j, j);
    for (int d = 0; d < dims; ++d) x[d * n_ + j] /= pivot;
    const int i_max = std::min(j + upper_, n_ - 1);
    for (int i = j + 1; i <= i_max; ++i) {
      const double a = at(j, i);
      if (a == 0.0) continue;
      for (int d = 0; d < dims; ++d) x[d * n_ + i] -= a * x[d * n_ + j];
    }
  }
  for (int j = n_ - 1; j >= 0; --j) {
    const int i_min = std::max(0, j - lower_);
    for (int i = i_min; i < j; ++i) {
      const double a = at(j, i);
      if (a == 0.0) continue;
      for (int d = 0; d < dims; ++d) x[d * n_ + i] -= a * x[d * n_ + j];
    }
  }
}

void Minco::set_conditions(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail, int pieces) {
  assert(head.rows() == 3 && tail.rows() == 3 && head.cols() == tail.cols() && pieces >= 1);
  n_ = pieces;
  dims_ = static_cast<int>(head.cols());
  head_ = head;
  tail_ = tail;
  a_.resize(6 * n_, 6, 6);
  b_.resize(6 * n_, dims_);
  c_.resize(6 * n_, dims_);
  // Derivative order of each row: head (0, 1, 2), per junction (3, 4, 0, 0, 1, 2), tail (0, 1, 2).
  row_order_.resize(6 * n_);
  for (int r = 0; r < 3; ++r) row_order_[r] = row_order_[6 * n_ - 3 + r] = r;
  for (int i = 0; i < n_ - 1; ++i) {
    const int orders[6] = {3, 4, 0, 0, 1, 2};
    for (int k = 0; k < 6; ++k) row_order_[6 * i + 3 + k] = orders[k];
  }
  fill_matrix(Eigen::VectorXd::Ones(n_));
  a_.factorize();
  unit_ = a_;
}

void Minco::fill_matrix(const Eigen::VectorXd& durations) {
  a_.set_zero();
  // Row order (per junction: jerk, snap, waypoint, position, velocity, acceleration) keeps the
  // matrix within bandwidth 6 and needs no pivoting.
  a_.at(0, 0) = 1.0;
  a_.at(1, 1) = 1.0;
  a_.at(2, 2) = 2.0;
  for (int i = 0; i < n_ - 1; ++i) {
    const double t1 = durations[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i + 3, c = 6 * i;
    a_.at(r, c + 3) = 6.0;
    a_.at(r, c + 4) = 24.0 * t1;
    a_.at(r, c + 5) = 60.0 * t2;
    a_.at(r, c + 9) = -6.0;
    a_.at(r + 1, c + 4) = 24.0;
    a_.at(r + 1, c + 5) = 120.0 * t1;
    a_.at(r + 1, c + 10) = -24.0;
    a_.at(r + 2, c + 0) = 1.0;
    a_.at(r + 2, c + 1) = t1;
    a_.at(r + 2, c + 2) = t2;
    a_.at(r + 2, c + 3) = t3;
    a_.at(r + 2, c + 4) = t4;
    a_.at(r + 2, c + 5) = t5;
    a_.at(r + 3, c + 0) = 1.0;
    a_.at(r + 3, c + 1) = t1;
    a_.at(r + 3, c + 2) = t2;
    a_.at(r + 3, c + 3) = t3;
    a_.at(r + 3, c + 4) = t4;
    a_.at(r + 3, c + 5) = t5;
    a_.at(r + 3, c + 6) = -1.0;
    a_.at(r + 4, c + 1) = 1.0;
    a_.at(r + 4, c + 2) = 2.0 * t1;
    a_.at(r + 4, c + 3) = 3.0 * t2;
    a_.at(r + 4, c + 4) = 4.0 * t3;
    a_.at(r + 4, c + 5) = 5.0 * t4;
    a_.at(r + 4, c + 7) = -1.0;
    a_.at(r + 5, c + 2) = 2.0;
    a_.at(r + 5, c + 3) = 6.0 * t1;
    a_.at(r + 5, c + 4) = 12.0 * t2;
    a_.at(r + 5, c + 5) = 20.0 * t3;
    a_.at(r + 5, c + 8) = -2.0;
  }
  {
    const double t1 = durations[n_ - 1], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * n_ - 3, c = 6 * (n_ - 1);
    a_.at(r, c + 0) = 1.0;
    a_.at(r, c + 1) = t1;
    a_.at(r, c + 2) = t2;
    a_.at(r, c + 3) = t3;
    a_.at(r, c + 4) = t4;
    a_.at(r, c + 5) = t5;
    a_.at(r + 1, c + 1) = 1.0;
    a_.at(r + 1, c + 2) = 2.0 * t1;
    a_.at(r + 1, c + 3) = 3.0 * t2;
    a_.at(r + 1, c + 4) = 4.0 * t3;
    a_.at(r + 1, c + 5) = 5.0 * t4;
    a_.at(r + 2, c + 2) = 2.0;
    a_.at(r + 2, c + 3) = 6.0 * t1;
    a_.at(r + 2, c + 4) = 12.0 * t2;
    a_.at(r + 2, c + 5) = 20.0 * t3;
  }
}

void Minco::set_parameters(const Eigen::MatrixXd& inner, const Eigen::VectorXd& durations) {
  assert(inner.rows() == dims_ && inner.cols() == n_ - 1 && durations.size() == n_);
  t_ = durations;
  b_.setZero();
  b_.topRows<3>() = head_;
  for (int i = 0; i < n_ - 1; ++i) b_.row(6 * i + 5) = inner.col(i).transpose();
  b_.bottomRows<3>() = tail_;
  uniform_ = (durations.array() == durations[0]).all();
  if (uniform_) {
    set_scales(durations[0]);
  } else {
    fill_matrix(durations);
    a_.factorize();
  }
  c_ = b_;
  solve(c_);
}

void Minco::set_scales(double h) {
  // Coefficient j of a piece in the time scaled by h is h^j times it in unit time, and a row of
  // derivative order m carries h^-m: A(h) = R A(1) C^-1 with R = diag(h^-m), C = diag(h^-j). So
  // A(1), factored once per piece count, serves every uniform duration.
  double pw[6] = {1.0, h, h * h, 0.0, 0.0, 0.0};
  for (int k = 3; k < 6; ++k) pw[k] = pw[k - 1] * h;
  row_scale_.resize(6 * n_);  // R^-1
  col_scale_.resize(6 * n_);  // C
  for (int r = 0; r < 6 * n_; ++r) {
    row_scale_[r] = pw[row_order_[r]];
    col_scale_[r] = 1.0 / pw[r % 6];
  }
}

void Minco::solve(Eigen::MatrixXd& b) const {
  if (uniform_)
    solve_uniform(b, false);
  else
    a_.solve(b);
}

void Minco::solve_transposed(Eigen::MatrixXd& b) const {
  if (uniform_)
    solve_uniform(b, true);
  else
    a_.solve_transposed(b);
}

void Minco::solve_uniform(Eigen::MatrixXd& b, bool transposed) const {
  // A(h)^-1 = C A(1)^-1 R^-1 and A(h)^-T = R^-1 A(1)^-T C: scale the rows, solve, scale again.
  b.array().colwise() *= (transposed ? col_scale_ : row_scale_).array();
  if (transposed)
    unit_.solve_transposed(b);
  else
    unit_.solve(b);
  b.array().colwise() *= (transposed ? row_scale_ : col_scale_).array();
}

double Minco::jerk_energy(double w, Eigen::MatrixXd& gd_c, Eigen::VectorXd& gd_t) const {
  double energy = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double t1 = t_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    for (int d = 0; d < dims_; ++d) {
      const double c3 = c_(6 * i + 3, d), c4 = c_(6 * i + 4, d), c5 = c_(6 * i + 5, d);
      energy += 36.0 * c3 * c3 * t1 + 144.0 * c3 * c4 * t2 + 192.0 * c4 * c4 * t3 +
                240.0 * c3 * c5 * t3 + 720.0 * c4 * c5 * t4 + 720.0 * c5 * c5 * t5;
      gd_c(6 * i + 3, d) += w * (72.0 * c3 * t1 + 144.0 * c4 * t2 + 240.0 * c5 * t3);
      gd_c(6 * i + 4, d) += w * (144.0 * c3 * t2 + 384.0 * c4 * t3 + 720.0 * c5 * t4);
      gd_c(6 * i + 5, d) += w * (240.0 * c3 * t3 + 720.0 * c4 * t4 + 1440.0 * c5 * t5);
      gd_t[i] += w * (36.0 * c3 * c3 + 288.0 * c3 * c4 * t1 + 576.0 * c4 * c4 * t2 +
                      720.0 * c3 * c5 * t2 + 2880.0 * c4 * c5 * t3 + 3600.0 * c5 * c5 * t4);
    }
  }
  return energy;
}

namespace {
/// Derivatives 1..5 of piece `piece` at local time t, as rows 1..5 of `out` (6 x D).
void end_derivatives(const Eigen::MatrixXd& c, int piece, double t, Eigen::MatrixXd& out) {
  const double t2 = t * t, t3 = t2 * t;
  const auto c1 = c.row(6 * piece + 1), c2 = c.row(6 * piece + 2), c3 = c.row(6 * piece + 3),
             c4 = c.row(6 * piece + 4), c5 = c.row(6 * piece + 5);
  out.row(1) = c1 + 2.0 * t * c2 + 3.0 * t2 * c3 + 4.0 * t3 * c4 + 5.0 * t3 * t * c5;
  out.row(2) = 2.0 * c2 + 6.0 * t * c3 + 12.0 * t2 * c4 + 20.0 * t3 * c5;
  out.row(3) = 6.0 * c3 + 24.0 * t * c4 + 60.0 * t2 * c5;
  out.row(4) = 24.0 * c4 + 120.0 * t * c5;
  out.row(5) = 120.0 * c5;
}
}  // namespace

void Minco::propagate(Eigen::MatrixXd& gd_c, Eigen::VectorXd& gd_t,
                      Eigen::MatrixXd& gd_inner) const {
  // Adjoint: A^T lambda = dJ/dc; then dJ/db = lambda and dJ/dT_i -= lambda^T (dA/dT_i) c, where
  // d(row)/dT_i of a row that evaluates derivative m of piece i at T_i is derivative m + 1.
  solve_transposed(gd_c);
  const Eigen::MatrixXd& lambda = gd_c;
  derivs_.resize(6, dims_);
  gd_inner.resize(dims_, n_ - 1);
  for (int i = 0; i < n_ - 1; ++i) {
    const int r = 6 * i + 3;
    gd_inner.col(i) = lambda.row(r + 2).transpose();
    end_derivatives(c_, i, t_[i], derivs_);
    gd_t[i] -= lambda.row(r).dot(derivs_.row(4)) + lambda.row(r + 1).dot(derivs_.row(5)) +
               lambda.row(r + 2).dot(derivs_.row(1)) + lambda.row(r + 3).dot(derivs_.row(1)) +
               lambda.row(r + 4).dot(derivs_.row(2)) + lambda.row(r + 5).dot(derivs_.row(3));
  }
  const int i = n_ - 1, r = 6 * n_ - 3;
  end_derivatives(c_, i, t_[i], derivs_);
  gd_t[i] -= lambda.row(r).dot(derivs_.row(1)) + lambda.row(r + 1).dot(derivs_.row(2)) +
             lambda.row(r + 2).dot(derivs_.row(3));
}

void Minco::waypoint_sensitivities(Eigen::MatrixXd& out) const {
  out.setZero(6 * n_, std::max(0, n_ - 1));
  for (int i = 0; i + 1 < n_; ++i) {
    double* col = out.col(i).data();
    col[6 * i + 5] = 1.0;  // the waypoint row of junction i (order 0: R^-1 leaves it)
    (uniform_ ? unit_ : a_).solve_column(col, 6 * i + 5);
    if (uniform_) out.col(i).array() *= col_scale_.array();
  }
}

Eigen::MatrixXd Minco::uniform_time_sensitivity() const {
  // A c = b with b independent of T: dc/dT = -A^-1 (dA/dT) c, where dA/dT = sum_i (dA/dT_i) / N.
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(6 * n_, dims_);
  Eigen::MatrixXd d(6, dims_);
  for (int i = 0; i < n_ - 1; ++i) {
    const int r = 6 * i + 3;
    end_derivatives(c_, i, t_[i], d);
    v.row(r) = d.row(4);
    v.row(r + 1) = d.row(5);
    v.row(r + 2) = d.row(1);
    v.row(r + 3) = d.row(1);
    v.row(r + 4) = d.row(2);
    v.row(r + 5) = d.row(3);
  }
  end_derivatives(c_, n_ - 1, t_[n_ - 1], d);
  v.row(6 * n_ - 3) = d.row(1);
  v.row(6 * n_ - 2) = d.row(2);
  v.row(6 * n_ - 1) = d.row(3);
  v /= n_;
  solve(v);
  return -v;
}

}  // namespace uneven::backend
