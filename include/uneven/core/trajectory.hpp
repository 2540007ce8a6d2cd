#pragma once
/// Piecewise-polynomial trajectories: the value type the back end returns and the simulator and
/// metrics consume.
#include <Eigen/Core>
#include <vector>

namespace uneven {

/// N quintic pieces in D channels: piece i is sum_k C(6 i + k, d) t^k for t in [0, T_i].
struct PiecewiseQuintic {
  Eigen::VectorXd durations;  ///< T_i [s]
  Eigen::MatrixXd coeffs;     ///< 6 N x D, ascending powers

  int pieces() const { return static_cast<int>(durations.size()); }
  int channels() const { return static_cast<int>(coeffs.cols()); }
  double total_duration() const { return durations.sum(); }
  /// Derivative `order` (0..5) at global time t (clamped to [0, total]), per channel.
  Eigen::VectorXd eval(double t, int order) const;
  /// Appends `next`'s pieces (same channels) after this one's end.
  void append(const PiecewiseQuintic& next);
};

/// Evaluates a PiecewiseQuintic at times that mostly increase, in O(1) per time instead of
/// eval's scan from the first piece (which made a dense resampling quadratic in the length:
/// 11 % of a field200 bench). The piece's start is the running sum of the durations before it,
/// so a value can differ from eval's (which subtracts them one by one from t) by rounding.
class QuinticCursor {
 public:
  explicit QuinticCursor(const PiecewiseQuintic& q) : q_(q) {}
  /// Moves to the piece of t (clamped to [0, total], a piece's end belonging to it, as in eval).
  void seek(double t);
  /// Derivative `order` (0..5) of channel c at the time last sought.
  double value(int order, int c) const;

 private:
  const PiecewiseQuintic& q_;
  int i_ = 0;           // current piece
  double start_ = 0.0;  // its start time
  double tau_ = 0.0;    // time since its start
};

/// A time-stamped planar pose: a trajectory given as samples (CSV input, other planners).
struct TimedPose {
  double t = 0.0, x = 0.0, y = 0.0, yaw = 0.0;  ///< [s, m, m, rad]
};

/// A planar trajectory: x, y as one piecewise quintic, yaw as another (its own pieces).
struct Trajectory {
  PiecewiseQuintic xy;   ///< 2 channels [m]
  PiecewiseQuintic yaw;  ///< 1 channel [rad], unwrapped
  double duration() const { return xy.total_duration(); }
  /// Appends `next` (which should start where this one ends) after this one's end.
  void append(const Trajectory& next) {
    xy.append(next.xy);
    yaw.append(next.yaw);
  }
};

}  // namespace uneven
