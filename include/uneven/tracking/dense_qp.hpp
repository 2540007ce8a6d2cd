#pragma once
/// A dense strictly convex QP with sparse two-sided rows, solved exactly by the dual active-set
/// method of Goldfarb and Idnani (Math. Programming 27, 1983; the method of R's quadprog). It
/// starts at the unconstrained minimiser and adds the most violated constraint per iteration,
/// dropping any whose multiplier would turn negative, so it ends after about as many iterations
/// as constraints are active at the solution. The MPC's QPs have a handful active among 240 one-
/// sided rows, where an ADMM iteration needs a hundred or more iterations for 1e-5.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace uneven::tracking {

/// lower <= c0 x[i0] + c1 x[i1] <= upper (i1 < 0: one term). Either bound may be infinite.
struct SparseRow {
  int i0 = 0, i1 = -1;
  double c0 = 1.0, c1 = 0.0;
  double lower = 0.0, upper = 0.0;
};

struct DenseQpResult {
  bool solved = false;  ///< false: infeasible or at the iteration cap (x is the last iterate)
  int iterations = 0;   ///< constraints added or dropped
  int active = 0;       ///< active constraints at the end
};

class DenseQp {
 public:
  /// min 1/2 x' G x + a' x subject to the rows; `llt` is the Cholesky factor of G (positive
  /// definite). `x` on return: the minimiser (to `feasibility_tol` on every row).
  DenseQpResult solve(const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::VectorXd& a,
                      const std::vector<SparseRow>& rows, Eigen::VectorXd& x, int max_iterations,
                      double feasibility_tol = 1e-9);

 private:
  void add_constraint(int n);
  void drop_constraint(int k);
  Eigen::MatrixXd j_, r_;  // J = L^-T rotated, so that J' N = [R; 0] for the active normals N
  Eigen::VectorXd d_, z_, rr_, u_;
  std::vector<int> active_;  // 2 row + side (0: lower, 1: upper)
  int q_ = 0;
};

}  // namespace uneven::tracking
