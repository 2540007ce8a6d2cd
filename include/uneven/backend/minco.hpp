#pragma once
/// MINCO for minimum jerk (s = 3): the unique piecewise quintic with given interior waypoints,
/// piece durations and boundary position, velocity and acceleration that is C^4 at the waypoints
/// (Wang et al., "Geometrically constrained trajectory optimization for multicopters", 2022).
/// Coefficients come from one banded 6N x 6N solve; gradients of any cost with respect to the
/// coefficients map back to waypoints and durations with one transposed solve.
#include <Eigen/Core>
#include <vector>

namespace uneven::backend {

/// Banded LU without pivoting (the MINCO matrix needs none), bandwidth `lower` / `upper`.
class BandedLu {
 public:
  void resize(int n, int lower, int upper);
  double& at(int i, int j) { return band_[static_cast<std::size_t>((upper_ + i - j) * n_ + j)]; }
  double at(int i, int j) const {
    return band_[static_cast<std::size_t>((upper_ + i - j) * n_ + j)];
  }
  void set_zero();
  void factorize();
  /// Solves A X = B in place (B: n x k).
  void solve(Eigen::MatrixXd& b) const;
  /// Solves A^T X = B in place.
  void solve_transposed(Eigen::MatrixXd& b) const;
  /// Solves A x = b in place for one contiguous column whose entries above `first` are zero
  /// (the forward substitution starts there).
  void solve_column(double* x, int first) const;

 private:
  int n_ = 0, lower_ = 0, upper_ = 0;
  std::vector<double> band_;
};

class Minco {
 public:
  /// `head` and `tail` are 3 x D: position, velocity, acceleration rows.
  void set_conditions(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail, int pieces);
  /// `inner` is D x (N - 1), `durations` has N entries > 0. Builds and solves for the
  /// coefficients.
  void set_parameters(const Eigen::MatrixXd& inner, const Eigen::VectorXd& durations);

  const Eigen::MatrixXd& coeffs() const { return c_; }  ///< 6N x D
  const Eigen::VectorXd& durations() const { return t_; }
  int pieces() const { return n_; }

  /// Jerk energy sum_i int ||p'''||^2 dt; adds `weight` times its gradient to gd_c (6N x D) and
  /// gd_t (N) and returns the unweighted energy.
  double jerk_energy(double weight, Eigen::MatrixXd& gd_c, Eigen::VectorXd& gd_t) const;

  /// Given the partial gradient of a cost with respect to the coefficients (gd_c) and its
  /// explicit partial with respect to the durations (gd_t, updated in place to the total), writes
  /// the gradient with respect to the interior waypoints (D x (N - 1)). gd_c is consumed.
  void propagate(Eigen::MatrixXd& gd_c, Eigen::VectorXd& gd_t, Eigen::MatrixXd& gd_inner) const;

  /// d(coefficients)/d(interior waypoint i), the same for every channel: column i of `out`
  /// (6N x (N - 1)).
  void waypoint_sensitivities(Eigen::MatrixXd& out) const;
  /// d(coefficients)/dT when every duration is T / N (6N x D).
  Eigen::MatrixXd uniform_time_sensitivity() const;

 private:
  void fill_matrix(const Eigen::VectorXd& durations);
  void set_scales(double h);
  void solve(Eigen::MatrixXd& b) const;             // A x = b for the current durations
  void solve_transposed(Eigen::MatrixXd& b) const;  // A^T x = b
  void solve_uniform(Eigen::MatrixXd& b, bool transposed) const;  // both, from A(1)
  int n_ = 0, dims_ = 0;
  Eigen::MatrixXd head_, tail_;
  Eigen::VectorXd t_;
  Eigen::MatrixXd b_, c_;
  BandedLu a_;     // the matrix of the current durations, factored (non-uniform durations)
  BandedLu unit_;  // the matrix of unit durations, factored once per piece count
  bool uniform_ = false;
  std::vector<int> row_order_;             // derivative order of each row
  Eigen::VectorXd row_scale_, col_scale_;  // R^-1 and C of the current uniform duration
  mutable Eigen::MatrixXd derivs_;         // 6 x D scratch for propagate (no allocation per call)
};

}  // namespace uneven::backend
