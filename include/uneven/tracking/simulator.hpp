#pragma once
/// A car-like robot on the terrain (CONTRACT.md section 10): kinematic bicycle at the rear axle,
/// body-frame longitudinal dynamics with gravity along the slope, steering lag and limits. The
/// ground contact is the plane fit of DESIGN.md 2.1 evaluated at the true pose from the cloud,
/// not the planner's interpolated grid.
#include <memory>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/plane_fit.hpp"
#include "uneven/mapping/point_index.hpp"

namespace uneven::tracking {

/// The simulator's ground truth: the preprocessed cloud with its index and the mapping's plane
/// fit (with at least three points per fit: fewer fix no plane and count as unseen, flat
/// ground). Immutable after construction; share one between threads.
class Ground {
 public:
  Ground(const std::vector<Point3>& points, const config::MappingConfig& mapping);
  const mapping::PlaneFitter& fitter() const { return *fitter_; }
  /// The preprocessed cloud and its xy buckets (the bullet plant's heightfield is built from it).
  const mapping::PointIndex& index() const { return *index_; }

 private:
  std::unique_ptr<mapping::PointIndex> index_;
  std::unique_ptr<mapping::PlaneFitter> fitter_;
};

/// The robot's true state.
struct VehicleState {
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< rear axle in the plane, heading [m, m, rad]
  double v = 0.0;                      ///< body-frame longitudinal speed [m/s]
  double steer = 0.0;                  ///< steering angle [rad]
};

/// The ground under a pose: what the robot's IMU would report about its attitude.
struct Contact {
  double z = 0.0;           ///< ground height [m]
  double cos_phi_x = 1.0;   ///< horizontal projection of the body x axis
  double sin_vphi_x = 0.0;  ///< sine of the pitch of the body x axis (> 0 nose up)
  double cos_xi = 1.0;      ///< cosine of the inclination
  double sigma = 0.0;
  bool known = true;  ///< false: too few points under the pose (flat ground assumed)
};

/// What the drive receives: motor acceleration and steering setpoint.
struct MotorCommand {
  double accel = 0.0;           ///< motor acceleration before the a_lon clamp [m/s^2]
  double steer_setpoint = 0.0;  ///< [rad]
  bool brake = false;           ///< hold the wheels (the kinematic plant stops at once)
};

/// The steering servo both plants share (CONTRACT.md section 10): a first-order lag towards the
/// setpoint (without lag, as fast as the rate allows), rate and angle limits. Returns the
/// steering angle after h seconds.
double steer_servo(double steer, double setpoint, double h, const config::VehicleConfig& vehicle);

class Simulator {
 public:
  /// Reads `vehicle` and `limits` (the robot's own limits) and `tracking.sim_substeps`.
  /// Keeps a reference to `ground`, which must outlive the simulator.
  Simulator(const mapping::PlaneFitter& ground, const config::TrackingOptions& config);

  /// The plane fit at the pose and its attitude factors. The last pose's contact is kept: the
  /// drive reads it before a step and the step's first substep needs it again.
  Contact contact(double x, double y, double yaw);
  /// Advances `s` by dt: v' = clamp(accel, +-a_lon) - g sin(pitch), |v| <= v_max; steering
  /// follows its setpoint through a first-order lag with rate and angle limits; the pose moves
  /// along the contact plane (planar speed v cos phi_x, yaw rate v tan(steer) / L cos xi).
  void step(VehicleState& s, const MotorCommand& u, double dt);
  /// Contact evaluations that found too few points (flat ground was assumed there).
  int unknown_contacts() const { return unknown_contacts_; }

 private:
  const mapping::PlaneFitter& ground_;
  mapping::FitWorkspace ws_;
  config::VehicleConfig vehicle_;
  config::LimitsConfig limits_;
  int substeps_;
  int unknown_contacts_ = 0;
  bool have_last_ = false;
  double last_x_ = 0.0, last_y_ = 0.0, last_yaw_ = 0.0;
  Contact last_;
};

}  // namespace uneven::tracking
