#include "uneven/frontend/dubins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uneven::frontend {
namespace {

double mod2pi(double a) {
  double m = std::fmod(a, kTwoPi);
  if (m < 0.0) m += kTwoPi;
  return m;
}

struct Candidate {
  bool ok = false;
  double t = 0, p = 0, q = 0;
};

}  // namespace

DubinsPath::DubinsPath(const Pose2& from, const Pose2& to, double radius)
    : from_(from), radius_(radius) {
  // Normalised problem: start at the origin facing alpha, goal at (d, 0) facing beta.
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / radius;
  if (d < 1e-12 && std::abs(wrap_angle(to.yaw - from.yaw)) < 1e-12) return;  // same pose: length 0
  const double th = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  const double alpha = mod2pi(from.yaw - th), beta = mod2pi(to.yaw - th);
  const double sa = std::sin(alpha), sb = std::sin(beta), ca = std::cos(alpha), cb = std::cos(beta);
  const double cab = std::cos(alpha - beta), d2 = d * d;

  Candidate c[6];
  // LSL
  if (double tmp = 2.0 + d2 - 2.0 * cab + 2.0 * d * (sa - sb); tmp >= 0.0) {
    const double phi = std::atan2(cb - ca, d + sa - sb);
    c[0] = {true, mod2pi(phi - alpha), std::sqrt(tmp), mod2pi(beta - phi)};
  }
  // RSR
  if (double tmp = 2.0 + d2 - 2.0 * cab + 2.0 * d * (sb - sa); tmp >= 0.0) {
    const double phi = std::atan2(ca - cb, d - sa + sb);
    c[1] = {true, mod2pi(alpha - phi), std::sqrt(tmp), mod2pi(phi - beta)};
  }
  // LSR
  if (double tmp = -2.0 + d2 + 2.0 * cab + 2.0 * d * (sa + sb); tmp >= 0.0) {
    const double p = std::sqrt(tmp);
    const double phi = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    c[2] = {true, mod2pi(phi - alpha), p, mod2pi(phi - beta)};
  }
  // RSL
  if (double tmp = -2.0 + d2 + 2.0 * cab - 2.0 * d * (sa + sb); tmp >= 0.0) {
    const double p = std::sqrt(tmp);
    const double phi = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    c[3] = {true, mod2pi(alpha - phi), p, mod2pi(beta - phi)};
  }
  // RLR
  if (double tmp = (6.0 - d2 + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0; std::abs(tmp) <= 1.0) {
    const double p = mod2pi(kTwoPi - std::acos(tmp));
    const double t = mod2pi(alpha - std::atan2(ca - cb, d - sa + sb) + 0.5 * p);
    c[4] = {true, t, p, mod2pi(alpha - beta - t + p)};
  }
  // LRL
  if (double tmp = (6.0 - d2 + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0; std::abs(tmp) <= 1.0) {
    const double p = mod2pi(kTwoPi - std::acos(tmp));
    const double t = mod2pi(-alpha - std::atan2(ca - cb, d + sa - sb) + 0.5 * p);
    c[5] = {true, t, p, mod2pi(beta - alpha - t + p)};
  }
  static const std::array<Segment, 3> kWords[6] = {
      {kLeft, kStraight, kLeft},  {kRight, kStraight, kRight}, {kLeft, kStraight, kRight},
      {kRight, kStraight, kLeft}, {kRight, kLeft, kRight},     {kLeft, kRight, kLeft}};
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    if (!c[i].ok) continue;
    const double len = c[i].t + c[i].p + c[i].q;
    if (len < best) {
      best = len;
      word_ = kWords[i];
      t_ = {c[i].t, c[i].p, c[i].q};
    }
  }
}

Pose2 DubinsPath::at(double s) const {
  double rem = std::clamp(s / radius_, 0.0, t_[0] + t_[1] + t_[2]);
  // Integrate in normalised units from the start pose.
  double x = 0.0, y = 0.0, th = from_.yaw;
  for (int i = 0; i < 3 && rem > 0.0; ++i) {
    const double u = std::min(rem, t_[i]);
    rem -= u;
    switch (word_[i]) {
      case kLeft:
        x += std::sin(th + u) - std::sin(th);
        y += -std::cos(th + u) + std::cos(th);
        th += u;
        break;
      case kRight:
        x += -std::sin(th - u) + std::sin(th);
        y += std::cos(th - u) - std::cos(th);
        th -= u;
        break;
      case kStraight:
        x += u * std::cos(th);
        y += u * std::sin(th);
        break;
    }
  }
  return {from_.x + x * radius_, from_.y + y * radius_, wrap_angle(th)};
}

}  // namespace uneven::frontend
