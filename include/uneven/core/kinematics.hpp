#pragma once
/// Planar kinematics sampled in time: the common input of the metrics and of the tracking
/// reference, from a polynomial trajectory or from time-stamped poses.
#include <vector>

#include "uneven/core/trajectory.hpp"

namespace uneven {

/// Planar kinematics at one instant: what the terrain-coupled quantities are computed from.
struct KinematicSample {
  double t, x, y, yaw;    ///< [s, m, m, rad], yaw unwrapped
  double vx, vy, ax, ay;  ///< world-frame velocity and acceleration [m/s, m/s^2]
  double yaw_rate;        ///< [rad/s]
};

/// Exact derivatives of the polynomials every `dt` seconds and at the end.
std::vector<KinematicSample> sample_kinematics(const Trajectory& trajectory, double dt = 0.01);
/// Derivatives of time-stamped poses by finite differences (central inside, one-sided at the
/// ends; yaw unwrapped first). Needs at least two poses with increasing times.
std::vector<KinematicSample> kinematics_from_poses(const std::vector<TimedPose>& poses);

}  // namespace uneven
