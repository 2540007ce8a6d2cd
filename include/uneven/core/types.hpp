#pragma once
/// Value types that pass between stages.
#include <cmath>
#include <vector>

namespace uneven {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
/// Standard gravity, the one value every stage uses [m/s^2].
constexpr double kGravity = 9.81;

/// Planar pose in the map frame: position [m], heading [rad] (counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// A point of a terrain cloud in the map frame [m].
struct Point3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
};

/// Wraps an angle into [-pi, pi).
inline double wrap_angle(double a) {
  if (a >= -kPi && a < kPi) return a;  // the common case, exact and without fmod
  double w = std::fmod(a + kPi, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w - kPi;
}

/// One start-goal query of a benchmark.
struct PosePair {
  int id = 0;
  Pose2 start;
  Pose2 goal;
};

}  // namespace uneven
