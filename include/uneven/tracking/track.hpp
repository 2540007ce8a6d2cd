#pragma once
/// One tracking run: the simulated robot driven by the MPC along a reference, and the
/// tracking-error metric (CONTRACT.md section 8).
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/status.hpp"
#include "uneven/mapping/plane_fit.hpp"
#include "uneven/tracking/reference.hpp"

namespace uneven::tracking {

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
  int unknown_contacts = 0;  ///< contact evaluations without ground (flat assumed)
  long mpc_constrained = 0, mpc_failures = 0;
  double mpc_ms_mean = 0.0, mpc_ms_max = 0.0;  ///< controller solve time per period
  double wall_s = 0.0, simulated_s = 0.0;
  std::vector<TrackSample> log;  ///< every control period, when asked for
};

/// Drives from the reference's start pose (at its start speed and steering) from t = 0 to the
/// end plus tracking.settle_s. Each period: measure (optional noise), MPC, the robot's drive
/// (speed loop with gravity compensation from its measured pitch, planar commands converted with
/// its measured attitude), integrate. Error above tracking.divergence_m stops the run; the
/// remaining periods count at that bound. `seed` selects the noise stream. A run that uses more
/// than `max_cpu_s` of the thread's CPU time stops as kTimeout (a safety net). Never throws.
TrackingResult track(const Reference& reference, const mapping::PlaneFitter& ground,
                     const config::Config& config, std::uint64_t seed, bool keep_log = false,
                     double max_cpu_s = 1e9);

}  // namespace uneven::tracking
