#include "uneven/tracking/mpc_qp.hpp"

#include <Eigen/Cholesky>

namespace uneven::tracking {

void condense_qp(const std::vector<PredictionStep>& steps, const MpcWeights& w,
                 const Eigen::VectorXd& d, Eigen::MatrixXd& h, Eigen::VectorXd& g) {
  const int n = static_cast<int>(steps.size());
  h.resize(2 * n, 2 * n);
  g.resize(2 * n);
  const Eigen::Matrix3d q_matrix = w.q.asDiagonal();
  Eigen::Matrix3d s = q_matrix;  // S_j = Q + A_{j+1}' S_{j+1} A_{j+1}
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const PredictionStep& sj = steps[static_cast<std::size_t>(j)];
    if (j == n - 1) {
      lambda = q_matrix * sj.free;
    } else {
      const Eigen::Matrix3d a1 = steps[static_cast<std::size_t>(j) + 1].a();
      s = q_matrix + a1.transpose() * s * a1;
      lambda = q_matrix * sj.free + a1.transpose() * lambda;
    }
    g.segment<2>(2 * j) = sj.b.transpose() * lambda;
    // Column block j: H_ij = B_i' V_i with V_j = S_j B_j and V_{i-1} = A_i' V_i.
    Eigen::Matrix<double, 3, 2> v = s * sj.b;
    for (int i = j; i >= 0; --i) {
      const PredictionStep& si = steps[static_cast<std::size_t>(i)];
      const Eigen::Matrix2d hij = si.b.transpose() * v;
      h.block<2, 2>(2 * i, 2 * j) = hij;
      if (i != j) h.block<2, 2>(2 * j, 2 * i) = hij.transpose();
      // A_i' V = V + e_yaw (a02 V_x + a12 V_y): only the yaw row changes.
      if (i > 0) v.row(2) += si.a02 * v.row(0) + si.a12 * v.row(1);
    }
  }
  // + R + D' Rd D, g + D' Rd d (D: first differences per channel, u_{-1} = 0).
  for (int k = 0; k < n; ++k)
    for (int ch = 0; ch < 2; ++ch) {
      const int i = 2 * k + ch;
      h(i, i) += w.r[ch] + w.rd[ch];
      g[i] += w.rd[ch] * d[i];
      if (k + 1 < n) {
        h(i, i) += w.rd[ch];
        h(i, i + 2) -= w.rd[ch];
        h(i + 2, i) -= w.rd[ch];
        g[i] -= w.rd[ch] * d[i + 2];
      }
    }
}

void riccati_minimiser(const std::vector<PredictionStep>& steps, const Eigen::Vector3d& e0,
                       const MpcWeights& w, const Eigen::VectorXd& d, Eigen::VectorXd& u) {
  // State x_k = (e_k, u_{k-1}), x_{k+1} = Ab x_k + Bb u_k + cb: Ab = diag(A_k, 0), Bb = (B_k; I),
  // cb = (c_k; 0). Stage k: x' Qx x + u' Ru u + 2 u' S x + 2 qx' x + 2 ru' u with Qx = diag(Q,
  // Rd) (e_k's weight: constant at k = 0), Ru = R + Rd, S = (0, -Rd), qx = (0, -Rd d_k), ru = Rd
  // d_k; terminal weight diag(Q, 0). V_k(x) = x' P x + 2 p' x + const, P = [P11 P12; P12' P22]
  // in the blocks (e, u_{k-1}). The zero blocks of Ab and the identity of Bb are used directly:
  // 3 x 3 and 2 x 3 products instead of 5 x 5 ones.
  using Mat23 = Eigen::Matrix<double, 2, 3>;
  using Mat25 = Eigen::Matrix<double, 2, 5>;
  const int n = static_cast<int>(steps.size());
  thread_local std::vector<Mat25> gains;
  thread_local std::vector<Eigen::Vector2d> feeds;
  gains.resize(static_cast<std::size_t>(n));
  feeds.resize(static_cast<std::size_t>(n));
  Eigen::Matrix3d p11 = w.q.asDiagonal();
  Eigen::Matrix<double, 3, 2> p12 = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix2d p22 = Eigen::Matrix2d::Zero();
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  Eigen::Vector2d p2 = Eigen::Vector2d::Zero();
  const Eigen::Matrix2d rd_matrix = w.rd.asDiagonal();
  for (int k = n - 1; k >= 0; --k) {
    const PredictionStep& st = steps[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d a = st.a();
    const Eigen::Vector2d dk = d.segment<2>(2 * k);
    // P cb + p, and Bb' P = (M1, M2).
    const Eigen::Vector3d pc1 = p11 * st.c + p1;
    const Eigen::Vector2d pc2 = p12.transpose() * st.c + p2;
    const Mat23 m1 = st.b.transpose() * p11 + p12.transpose();
    const Eigen::Matrix2d m2 = st.b.transpose() * p12 + p22;
    Eigen::Matrix2d quu = m1 * st.b + m2;
    quu.diagonal() += w.r + w.rd;
    const Mat23 qux1 = m1 * a;  // Qux = (M1 A, -Rd)
    const Eigen::Vector2d qu = w.rd.cwiseProduct(dk) + st.b.transpose() * pc1 + pc2;

    const Eigen::LLT<Eigen::Matrix2d> quu_llt(quu);
    const Mat23 k1 = -quu_llt.solve(qux1);
    const Eigen::Matrix2d k2 = quu_llt.solve(rd_matrix);
    const Eigen::Vector2d kf = -quu_llt.solve(qu);
    Mat25& kk = gains[static_cast<std::size_t>(k)];
    kk.leftCols<3>() = k1;
    kk.rightCols<2>() = k2;
    feeds[static_cast<std::size_t>(k)] = kf;
    // P <- Qxx + Qux' K with Qxx = diag(A' P11 A + Q, Rd); p <- qx + Qux' kf.
    p11 = a.transpose() * p11 * a + qux1.transpose() * k1;
    p11.diagonal() += w.q;
    p11 = 0.5 * (p11 + p11.transpose()).eval();  // symmetric against rounding
    p12 = qux1.transpose() * k2;
    p22 = rd_matrix - rd_matrix * k2;
    p22 = 0.5 * (p22 + p22.transpose()).eval();
    p1 = a.transpose() * pc1 + qux1.transpose() * kf;
    p2 = -w.rd.cwiseProduct(dk) - rd_matrix * kf;
  }
  u.resize(2 * n);
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  x.head<3>() = e0;
  for (int k = 0; k < n; ++k) {
    const PredictionStep& st = steps[static_cast<std::size_t>(k)];
    const Eigen::Vector2d uk =
        gains[static_cast<std::size_t>(k)] * x + feeds[static_cast<std::size_t>(k)];
    u.segment<2>(2 * k) = uk;
    Eigen::Matrix<double, 5, 1> next;
    next.head<3>() = st.a() * x.head<3>() + st.b * uk + st.c;
    next.tail<2>() = uk;
    x = next;
  }
}

}  // namespace uneven::tracking
