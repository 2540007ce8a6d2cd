#include "uneven/core/trajectory.hpp"

#include <algorithm>

namespace uneven {

namespace {
/// d^order/dt^order of channel c of piece i at tau: k! / (k - order)! tau^(k - order) per power k.
double derivative_at(const Eigen::MatrixXd& coeffs, int i, double tau, int order, int c) {
  double out = 0.0;
  for (int k = order; k < 6; ++k) {
    double f = 1.0;
    for (int m = 0; m < order; ++m) f *= (k - m);
    double p = 1.0;
    for (int m = 0; m < k - order; ++m) p *= tau;
    out += f * p * coeffs(6 * i + k, c);
  }
  return out;
}
}  // namespace

Eigen::VectorXd PiecewiseQuintic::eval(double t, int order) const {
  const int n = pieces();
  int i = 0;
  double tau = std::max(0.0, t);
  while (i < n - 1 && tau > durations[i]) {
    tau -= durations[i];
    ++i;
  }
  tau = std::min(tau, durations[i]);
  Eigen::VectorXd out(coeffs.cols());
  for (int c = 0; c < coeffs.cols(); ++c) out[c] = derivative_at(coeffs, i, tau, order, c);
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
  return derivative_at(q_.coeffs, i_, tau_, order, c);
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
