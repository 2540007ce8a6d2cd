#pragma once
/// The MPC's quadratic programme in the input deviations u_k (speed, steering) from the feed-
/// forward, k = 0 .. N-1, built from the prediction's structure:
///   min sum_k e_{k+1}' Q e_{k+1} + u_k' R u_k + (u_k - u_{k-1} + d_k)' Rd (u_k - u_{k-1} + d_k)
///   with e_{k+1} = A_k e_k + B_k u_k + c_k, e_0 the measured error, u_{-1} = 0
/// (d_k: the feed-forward's own input change). Two ways to the same minimiser:
/// - condensed: the dense Hessian and gradient in the stacked u (for the constrained solvers).
///   G' Q G and G' Q free come from two backward recursions in O(N^2) small products rather than
///   the O(N^3) dense product, which was most of the MPC's time;
/// - the unconstrained minimiser by a Riccati recursion on the state (e_k, u_{k-1}), O(N), no
///   dense factorisation: most control periods need nothing more.
#include <Eigen/Core>
#include <vector>

namespace uneven::tracking {

/// One step of the bicycle's error dynamics in (x, y, yaw): A_k is the identity but for the
/// yaw column's x and y entries (-v sin(yaw) dt, v cos(yaw) dt), which the recursions use.
struct PredictionStep {
  double a02 = 0.0, a12 = 0.0;    ///< A_k = I + (a02, a12, 0)' e_yaw'
  Eigen::Matrix<double, 3, 2> b;  ///< B_k
  Eigen::Vector3d c;              ///< c_k, the reference's one-step discretisation residual
  Eigen::Vector3d free;           ///< e_{k+1} with zero input deviations
  Eigen::Matrix3d a() const {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    m(0, 2) = a02;
    m(1, 2) = a12;
    return m;
  }
};

struct MpcWeights {
  Eigen::Vector3d q;      ///< state error (x, y, yaw), diagonal
  Eigen::Vector2d r, rd;  ///< input deviation and input change (speed, steering), diagonal
};

/// The condensed QP  u' h u + 2 g' u  (+ const): h is 2N x 2N, g 2N; `d` stacks d_k.
void condense_qp(const std::vector<PredictionStep>& steps, const MpcWeights& w,
                 const Eigen::VectorXd& d, Eigen::MatrixXd& h, Eigen::VectorXd& g);

/// The unconstrained minimiser u (2N) from the measured error e0, by the Riccati recursion.
void riccati_minimiser(const std::vector<PredictionStep>& steps, const Eigen::Vector3d& e0,
                       const MpcWeights& w, const Eigen::VectorXd& d, Eigen::VectorXd& u);

}  // namespace uneven::tracking
