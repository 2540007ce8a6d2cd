#pragma once
/// One tracking run: the simulated robot driven by the MPC along a reference, and the
/// tracking-error metric (CONTRACT.md section 8).
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/status.hpp"
#include "uneven/tracking/reference.hpp"
#include "uneven/tracking/simulator.hpp"

namespace uneven::tracking {

/// tracking.protocol authors: the error is taken against the reference this far ahead [s].
constexpr double kAuthorsErrorLead_s = 0.02;

/// One control period of the run.
struct TrackSample {
  double t, x, y, z, yaw, v, steer;  ///< robot (true state) [s, m, m, m, rad, m/s, rad]
  double ref_x, ref_y, error;        ///< reference at the same time and the xy distance [m]
};

struct TrackingResult {
  PlanStatus status = PlanStatus::kOk;  ///< kOk, kTrackingDiverged or kTimeout
  std::string message;
  double error_mean_m = 0.0, error_rmse_m = 0.0, error_max_m = 0.0;  ///< time-indexed, 100 Hz
  double cross_track_mean_m = 0.0;  ///< distance to the reference path, mean over the ticks run
  double final_position_error_m = 0.0, final_yaw_error_rad = 0.0;  ///< at the last tick
  int ticks = 0;             ///< control periods simulated (fewer after divergence)
  int unknown_contacts = 0;  ///< kinematic plant: contact evaluations without ground (flat)
  config::PlantKind plant = config::PlantKind::kKinematic;  ///< the plant driven
  long physics_steps = 0;                                   ///< bullet plant: physics steps
  long wheel_steps_airborne = 0, wheel_steps_sliding = 0;   ///< bullet plant: wheel-steps
  long mpc_constrained = 0, mpc_failures = 0;
  double mpc_ms_mean = 0.0, mpc_ms_max = 0.0;  ///< controller solve time per period
  double wall_s = 0.0, simulated_s = 0.0;
  std::vector<TrackSample> log;  ///< every control period, when asked for
};

/// Drives the plant `config.tracking.plant` names (plant.hpp) from the reference's start pose (at
/// its start speed and steering) from t = 0 to the end plus tracking.settle_s. Each period:
/// measure (optional noise), MPC, the robot's drive (speed loop with gravity compensation from
/// its measured pitch, planar commands converted with its measured attitude), step the plant.
/// Error above tracking.divergence_m stops the run; the remaining periods count at that bound.
/// `seed` selects the noise stream. A run that uses more than `max_cpu_s` of the thread's CPU
/// time stops as kTimeout (a safety net). Never throws for tracking outcomes; throws InputError
/// when the plant cannot be built (a heightfield beyond its size limit).
TrackingResult track(const Reference& reference, const Ground& ground,
                     const config::TrackingOptions& config, std::uint64_t seed,
                     bool keep_log = false, double max_cpu_s = 1e9);

}  // namespace uneven::tracking
