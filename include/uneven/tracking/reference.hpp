#pragma once
/// The trajectory a tracking run follows: time-indexed planar poses with the speed and steering
/// feed-forward of the planar kinematic bicycle.
#include <array>
#include <string>
#include <vector>

#include "uneven/core/kinematics.hpp"
#include "uneven/core/trajectory.hpp"

namespace uneven::tracking {

/// The reference at one time: planar pose, planar speed along the heading, steering angle.
struct ReferenceState {
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< [m, m, rad], yaw unwrapped (continuous in time)
  double v = 0.0;                      ///< planar speed along the heading [m/s]
  double steer = 0.0;                  ///< bicycle steering angle for the planar curvature [rad]
};

class Reference {
 public:
  /// `samples` with increasing times (at least two). Times are shifted to start at 0. The
  /// steering feed-forward is atan(L kappa) with kappa = yaw_rate v / max(v^2, 0.05^2) (finite at
  /// rest), clamped to +- max_steer_rad.
  Reference(const std::vector<KinematicSample>& samples, double wheelbase_m, double max_steer_rad);

  double duration() const { return t_.back(); }
  /// The xy box of the reference's samples [x_min, x_max, y_min, y_max] [m].
  std::array<double, 4> bounds() const;
  /// Linear interpolation at t; before 0 the start; after the end the final pose, at rest.
  ReferenceState at(double t) const;
  /// Distance from (x, y) to the reference path (its polyline), searched among the samples
  /// within `window_s` of time t.
  double distance_to_path(double x, double y, double t, double window_s = 2.0) const;

 private:
  std::vector<double> t_, x_, y_, yaw_, v_, steer_;
};

/// Reads a time-stamped trajectory CSV: a header naming at least t, x, y, yaw (any order, other
/// columns ignored, the format `uneven plan` writes), then finite numbers with strictly
/// increasing t; at least two rows. Throws InputError naming the file, line and column.
std::vector<TimedPose> read_trajectory_csv(const std::string& path);
/// The same from text (`source` names it in errors); for tests and fuzzing.
std::vector<TimedPose> parse_trajectory_csv(const std::string& text, const std::string& source);

}  // namespace uneven::tracking
