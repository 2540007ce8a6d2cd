#pragma once
/// Shortest forward paths of a car with a minimum turning radius (Dubins 1957), in the
/// six-word form of Shkel and Lumelsky (2001).
///
/// Written here rather than taken from OMPL 1.5.2: Debian's build keeps OMPL's internal asserts,
/// and its DubinsStateSpace aborts the process on about one in 5.6 million random state pairs
/// (e.g. "dubinsLSR: Assertion `fabs(p * sin(alpha + t) - ...) < 2 * DUBINS_EPS' failed").
#include <array>

#include "uneven/core/types.hpp"

namespace uneven::frontend {

class DubinsPath {
 public:
  enum Segment : char { kLeft, kStraight, kRight };

  /// The shortest path from `from` to `to` with turning radius `radius` [m] (> 0).
  DubinsPath(const Pose2& from, const Pose2& to, double radius);

  double length() const { return (t_[0] + t_[1] + t_[2]) * radius_; }  ///< [m]
  /// Pose at arc length s in [0, length()] (clamped).
  Pose2 at(double s) const;
  const std::array<Segment, 3>& word() const { return word_; }
  /// Normalised segment lengths (angles for turns) [rad or radius units].
  const std::array<double, 3>& segments() const { return t_; }

 private:
  Pose2 from_;
  double radius_;
  std::array<Segment, 3> word_{kLeft, kStraight, kLeft};
  std::array<double, 3> t_{0.0, 0.0, 0.0};
};

/// Length of the shortest Dubins path [m].
inline double dubins_length(const Pose2& from, const Pose2& to, double radius) {
  return DubinsPath(from, to, radius).length();
}

}  // namespace uneven::frontend
