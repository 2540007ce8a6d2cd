#include "uneven/tracking/dense_qp.hpp"

#include <cmath>
#include <limits>

namespace uneven::tracking {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The row's normal times v, with the side's sign (the upper side is -c' x >= -upper).
double row_dot(const SparseRow& row, int side, const Eigen::VectorXd& v) {
  double s = row.c0 * v[row.i0];
  if (row.i1 >= 0) s += row.c1 * v[row.i1];
  return side == 0 ? s : -s;
}

/// The slack of the one-sided constraint at x: >= 0 when satisfied.
double slack(const SparseRow& row, int side, const Eigen::VectorXd& x) {
  return side == 0 ? row_dot(row, 0, x) - row.lower : row_dot(row, 1, x) + row.upper;
}

}  // namespace

void DenseQp::add_constraint(int n) {
  // Rotate d's tail into its entry q (Givens), the same rotations on J's columns; d's head then
  // is R's new column.
  for (int j = n - 1; j > q_; --j) {
    const double a = d_[j - 1], b = d_[j];
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;  // hypot is slow
    d_[j - 1] = h;
    d_[j] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double jl = j_(k, j - 1), jr = j_(k, j);
      j_(k, j - 1) = c * jl + s * jr;
      j_(k, j) = -s * jl + c * jr;
    }
  }
  r_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  ++q_;
}

void DenseQp::drop_constraint(int k) {
  const int n = static_cast<int>(j_.rows());
  for (int c = k; c + 1 < q_; ++c) r_.col(c).head(c + 2) = r_.col(c + 1).head(c + 2);
  for (int i = k; i + 1 < q_; ++i) u_[i] = u_[i + 1];
  active_.erase(active_.begin() + k);
  --q_;
  // Columns k.. of R now have one entry below the diagonal: Givens on rows (j, j + 1).
  for (int j = k; j < q_; ++j) {
    const double a = r_(j, j), b = r_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;  // hypot is slow
    for (int col = j; col < q_; ++col) {
      const double top = r_(j, col), bottom = r_(j + 1, col);
      r_(j, col) = c * top + s * bottom;
      r_(j + 1, col) = -s * top + c * bottom;
    }
    r_(j + 1, j) = 0.0;
    for (int row = 0; row < n; ++row) {
      const double jl = j_(row, j), jr = j_(row, j + 1);
      j_(row, j) = c * jl + s * jr;
      j_(row, j + 1) = -s * jl + c * jr;
    }
  }
}

DenseQpResult DenseQp::solve(const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::VectorXd& a,
                             const std::vector<SparseRow>& rows, Eigen::VectorXd& x,
                             int max_iterations, double feasibility_tol) {
  const int n = static_cast<int>(a.size());
  DenseQpResult out;
  j_.setIdentity(n, n);
  llt.matrixU().solveInPlace(j_);  // J = U^-1 = L^-T: J J' = G^-1
  r_.setZero(n, n);
  d_.resize(n);
  z_.resize(n);
  rr_.resize(n);
  u_.resize(n);
  active_.clear();
  q_ = 0;
  x = -(j_ * (j_.transpose() * a));
  const int one_sided = 2 * static_cast<int>(rows.size());
  std::vector<char> is_active(static_cast<std::size_t>(one_sided), 0);

  while (out.iterations < max_iterations) {
    // Step 1: the most violated constraint, or done.
    int p = -1;
    double worst = -feasibility_tol;
    for (int c = 0; c < one_sided; ++c) {
      if (is_active[static_cast<std::size_t>(c)]) continue;
      const SparseRow& row = rows[static_cast<std::size_t>(c / 2)];
      if ((c % 2 == 0 ? row.lower : row.upper) == (c % 2 == 0 ? -kInf : kInf)) continue;
      const double s = slack(row, c % 2, x);
      if (s < worst) {
        worst = s;
        p = c;
      }
    }
    if (p < 0) {
      out.solved = true;
      break;
    }
    const SparseRow& row_p = rows[static_cast<std::size_t>(p / 2)];
    const int side_p = p % 2;
    double u_p = 0.0;
    // Step 2: move towards satisfying p, dropping constraints whose multipliers reach zero.
    while (out.iterations < max_iterations) {
      ++out.iterations;
      const double sign = side_p == 0 ? 1.0 : -1.0;
      d_ = sign * row_p.c0 * j_.row(row_p.i0).transpose();
      if (row_p.i1 >= 0) d_ += sign * row_p.c1 * j_.row(row_p.i1).transpose();
      z_ = j_.rightCols(n - q_) * d_.tail(n - q_);
      if (q_ > 0)
        rr_.head(q_) = r_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solve(d_.head(q_));
      double t1 = kInf;
      int drop = -1;
      for (int k = 0; k < q_; ++k)
        if (rr_[k] > 0.0 && u_[k] / rr_[k] < t1) {
          t1 = u_[k] / rr_[k];
          drop = k;
        }
      const double zn = row_dot(row_p, side_p, z_);
      const double s_p = slack(row_p, side_p, x);
      const double t2 = z_.lpNorm<Eigen::Infinity>() > 1e-14 && zn > 0.0 ? -s_p / zn : kInf;
      const double t = std::min(t1, t2);
      if (t == kInf) return out;  // no step satisfies p: the rows are infeasible
      if (t2 < kInf) x += t * z_;
      for (int k = 0; k < q_; ++k) u_[k] -= t * rr_[k];
      u_p += t;
      if (t == t2) {
        add_constraint(n);
        u_[q_ - 1] = u_p;
        active_.push_back(p);
        is_active[static_cast<std::size_t>(p)] = 1;
        break;
      }
      is_active[static_cast<std::size_t>(active_[static_cast<std::size_t>(drop)])] = 0;
      drop_constraint(drop);
    }
  }
  out.active = q_;
  return out;
}

}  // namespace uneven::tracking
