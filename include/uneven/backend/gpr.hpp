#pragma once
/// Gaussian-process regression with a squared-exponential kernel (PUTN's putn_gpr; COMPETITORS.md
/// section 1): k(a, b) = sf^2 exp(-|a - b|^2 / (2 l^2)), noise sn; mean k*^T (K + sn^2 I)^-1 y
/// and variance k(x, x) - k*^T (K + sn^2 I)^-1 k* (their code's variance formula is wrong; this
/// is the textbook one).
#include <Eigen/Core>
#include <vector>

namespace uneven::backend {

struct GprOptions {
  double length = 1.1284, sigma_f = 0.4048, sigma_n = 0.1033;  ///< their hyperparam.txt
};

struct GprPrediction {
  std::vector<double> mean, variance;
};

GprPrediction gpr_predict(const std::vector<Eigen::Vector3d>& inputs,
                          const std::vector<double>& targets,
                          const std::vector<Eigen::Vector3d>& queries, const GprOptions& options);

}  // namespace uneven::backend
