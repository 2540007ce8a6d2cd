#pragma once
/// The robot a tracking run drives (`tracking.plant`): reset to a pose, measure what its sensors
/// report, step under a motor command. Two plants:
/// - `kinematic` (CONTRACT.md section 10): the kinematic bicycle on the plane fit of the cloud,
///   body-frame longitudinal dynamics with gravity along the slope, no slip;
/// - `bullet`: a 13 kg four-wheel raycast vehicle in Bullet Physics on a heightfield built from the
///   cloud, with suspension, Ackermann steering, a force-limited drive, command latency and tyres
///   that slide beyond mu * F_z (tracking/bullet_plant.hpp).
/// The MPC and the drive's speed loop (track.hpp) are the same for both.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/tracking/simulator.hpp"

namespace uneven::tracking {

/// What the robot's localisation and IMU report.
struct PlantState {
  double x = 0.0, y = 0.0, z = 0.0;  ///< rear axle's ground point [m]
  double yaw = 0.0;                  ///< heading of the body x axis in the plane, unwrapped [rad]
  double v = 0.0;                    ///< body-frame longitudinal speed at the rear axle [m/s]
  double steer = 0.0;                ///< steering angle (bicycle equivalent) [rad]
  double cos_phi_x = 1.0, sin_vphi_x = 0.0, cos_xi = 1.0;  ///< attitude, as in Contact
};

/// Counters of what the plant met, for the run's summary.
struct PlantStats {
  int unknown_contacts = 0;       ///< kinematic: contacts without ground (flat assumed)
  long physics_steps = 0;         ///< bullet: physics steps taken
  long wheel_steps_airborne = 0;  ///< bullet: wheel-steps without ground contact
  long wheel_steps_sliding = 0;   ///< bullet: wheel-steps at the friction limit
};

/// The xy area a plant may need terrain for (the bullet plant builds its heightfield there).
struct PlantArea {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  ///< local frame [m]
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Places the robot at the rear-axle pose (x, y, yaw) on the ground, moving with planar speed
  /// `v_planar` along its heading with steering `steer`.
  virtual void reset(double x, double y, double yaw, double v_planar, double steer) = 0;
  virtual PlantState measure() = 0;
  /// Advances the robot by dt under the command.
  virtual void step(const MotorCommand& u, double dt) = 0;
  virtual PlantStats stats() const = 0;
};

/// The plant `config.tracking.plant` names, on `ground` (which must outlive it); `area` bounds
/// where the run can go (the bullet plant's terrain). Throws InputError when the bullet plant's
/// heightfield would be too large (more than 4e7 nodes).
std::unique_ptr<Plant> make_plant(const Ground& ground, const config::TrackingOptions& config,
                                  const PlantArea& area);

}  // namespace uneven::tracking
