#include "uneven/backend/gpr.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace uneven::backend {

GprPrediction gpr_predict(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& y,
                          const std::vector<Eigen::Vector3d>& q, const GprOptions& o) {
  GprPrediction out;
  const int n = static_cast<int>(x.size());
  const double sf2 = o.sigma_f * o.sigma_f, inv = 1.0 / (2.0 * o.length * o.length);
  auto kernel = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return sf2 * std::exp(-(a - b).squaredNorm() * inv);
  };
  if (n == 0) {
    out.mean.assign(q.size(), 0.0);
    out.variance.assign(q.size(), sf2);
    return out;
  }
  Eigen::MatrixXd k(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      k(i, j) = kernel(x[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(j)]) +
                (i == j ? o.sigma_n * o.sigma_n : 0.0);
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  Eigen::VectorXd yv(n);
  for (int i = 0; i < n; ++i) yv(i) = y[static_cast<std::size_t>(i)];
  const Eigen::VectorXd alpha = llt.solve(yv);
  for (const auto& p : q) {
    Eigen::VectorXd ks(n);
    for (int i = 0; i < n; ++i) ks(i) = kernel(p, x[static_cast<std::size_t>(i)]);
    out.mean.push_back(ks.dot(alpha));
    out.variance.push_back(sf2 - ks.dot(llt.solve(ks)));
  }
  return out;
}

}  // namespace uneven::backend
