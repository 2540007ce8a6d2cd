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
  // d_k; terminal weight diag(Q, 0). V_k(x) = x' P x + 2 p' x + const.
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  using Mat25 = Eigen::Matrix<double, 2, 5>;
  const int n = static_cast<int>(steps.size());
  thread_local std::vector<Mat25> gains;
  thread_local std::vector<Eigen::Vector2d> feeds;
  gains.resize(static_cast<std::size_t>(n));
  feeds.resize(static_cast<std::size_t>(n));
  Mat5 p = Mat5::Zero();
  p.topLeftCorner<3, 3>() = w.q.asDiagonal();
  Vec5 pv = Vec5::Zero();
  const Eigen::Matrix2d rd_matrix = w.rd.asDiagonal();
  for (int k = n - 1; k >= 0; --k) {
    const PredictionStep& st = steps[static_cast<std::size_t>(k)];
    Mat5 ab = Mat5::Zero();
    ab.topLeftCorner<3, 3>() = st.a();
    Eigen::Matrix<double, 5, 2> bb;
    bb.topRows<3>() = st.b;
    bb.bottomRows<2>().setIdentity();
    Vec5 cb = Vec5::Zero();
    cb.head<3>() = st.c;
    const Eigen::Vector2d dk = d.segment<2>(2 * k);

    const Eigen::Matrix<double, 2, 5> bp = bb.transpose() * p;
    const Vec5 pc = p * cb + pv;
    Eigen::Matrix2d quu = bp * bb;
    quu.diagonal() += w.r + w.rd;
    Mat25 qux = bp * ab;
    qux.rightCols<2>() -= rd_matrix;
    const Eigen::Vector2d qu = w.rd.cwiseProduct(dk) + bb.transpose() * pc;
    Mat5 qxx = ab.transpose() * p * ab;
    qxx.diagonal().head<3>() += w.q;
    qxx.diagonal().tail<2>() += w.rd;
    Vec5 qx = ab.transpose() * pc;
    qx.tail<2>() -= w.rd.cwiseProduct(dk);

    const Eigen::LLT<Eigen::Matrix2d> quu_llt(quu);
    Mat25& kk = gains[static_cast<std::size_t>(k)];
    Eigen::Vector2d& kf = feeds[static_cast<std::size_t>(k)];
    kk = -quu_llt.solve(qux);
    kf = -quu_llt.solve(qu);
    p = qxx + qux.transpose() * kk;
    p = 0.5 * (p + p.transpose()).eval();  // symmetric against rounding
    pv = qx + qux.transpose() * kf;
  }
  u.resize(2 * n);
  Vec5 x = Vec5::Zero();
  x.head<3>() = e0;
  for (int k = 0; k < n; ++k) {
    const PredictionStep& st = steps[static_cast<std::size_t>(k)];
    const Eigen::Vector2d uk =
        gains[static_cast<std::size_t>(k)] * x + feeds[static_cast<std::size_t>(k)];
    u.segment<2>(2 * k) = uk;
    Vec5 next;
    next.head<3>() = st.a() * x.head<3>() + st.b * uk + st.c;
    next.tail<2>() = uk;
    x = next;
  }
}

}  // namespace uneven::tracking
