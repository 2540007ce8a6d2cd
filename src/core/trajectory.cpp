#include "uneven/core/trajectory.hpp"

#include <algorithm>

namespace uneven {

Eigen::VectorXd PiecewiseQuintic::eval(double t, int order) const {
  const int n = pieces();
  int i = 0;
  double tau = std::max(0.0, t);
  while (i < n - 1 && tau > durations[i]) {
    tau -= durations[i];
    ++i;
  }
  tau = std::min(tau, durations[i]);
  // d^order/dt^order of t^k = k! / (k - order)! t^(k - order).
  Eigen::VectorXd out = Eigen::VectorXd::Zero(coeffs.cols());
  for (int k = order; k < 6; ++k) {
    double f = 1.0;
    for (int m = 0; m < order; ++m) f *= (k - m);
    double p = 1.0;
    for (int m = 0; m < k - order; ++m) p *= tau;
    out += f * p * coeffs.row(6 * i + k).transpose();
  }
  return out;
}

void QuinticCursor::seek(double t) {
  const int n = q_.pieces();
  t = std::max(0.0, t);
  if (t < start_) {  // backwards: from the first piece again
    i_ = 0;
    start_ = 0.0;
  }
  while (i_ < n - 1 && t - start_ > q_.durations[i_]) {
    start_ += q_.durations[i_];
    ++i_;
  }
  tau_ = std::min(t - start_, q_.durations[i_]);
}

double QuinticCursor::value(int order, int c) const {
  double out = 0.0;
  for (int k = order; k < 6; ++k) {
    double f = 1.0;
    for (int m = 0; m < order; ++m) f *= (k - m);
    double p = 1.0;
    for (int m = 0; m < k - order; ++m) p *= tau_;
    out += f * p * q_.coeffs(6 * i_ + k, c);
  }
  return out;
}

void PiecewiseQuintic::append(const PiecewiseQuintic& next) {
  if (pieces() == 0) {
    *this = next;
    return;
  }
  const Eigen::Index n = durations.size(), m = next.durations.size();
  durations.conservativeResize(n + m);
  durations.tail(m) = next.durations;
  const Eigen::Index rows = coeffs.rows();
  coeffs.conservativeResize(rows + next.coeffs.rows(), Eigen::NoChange);
  coeffs.bottomRows(next.coeffs.rows()) = next.coeffs;
}

}  // namespace uneven
