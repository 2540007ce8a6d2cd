#include "uneven/tracking/track.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "uneven/core/clock.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/types.hpp"
#include "uneven/tracking/mpc.hpp"
#include "uneven/tracking/plant.hpp"

namespace uneven::tracking {

TrackingResult track(const Reference& ref, const Ground& ground,
                     const config::TrackingOptions& config, std::uint64_t seed, bool keep_log,
                     double max_cpu_s) {
  const auto wall0 = std::chrono::steady_clock::now();
  const CpuBudget budget(max_cpu_s);  // the safety net counts this thread's CPU time
  const auto& tc = config.tracking;
  TrackingResult r;
  r.plant = tc.plant;
  // The plant's terrain covers the reference and as far around it as the run can stray.
  const std::array<double, 4> box = ref.bounds();
  const double margin = tc.divergence_m + 0.5;
  const std::unique_ptr<Plant> plant =
      make_plant(ground, config,
                 PlantArea{box[0] - margin, box[1] + margin, box[2] - margin, box[3] + margin});
  MpcController mpc(config);
  Rng rng(derive_seed(seed, 3));  // the noise stream of the pair's tracking seed
  auto noise = [&rng](double sd) { return sd > 0.0 ? sd * rng.normal() : 0.0; };

  const ReferenceState r0 = ref.at(0.0);
  // The authors' protocol: their robot model's centre (the wheelbase midpoint) is spawned on the
  // trajectory's rear-axle start, and the error is taken against the reference 0.02 s ahead.
  const bool authors = tc.protocol == config::TrackingProtocol::kAuthors;
  const double back = authors ? 0.5 * config.vehicle.wheelbase_m : 0.0;
  const double lead_s = authors ? kAuthorsErrorLead_s : 0.0;
  plant->reset(r0.x - back * std::cos(r0.yaw), r0.y - back * std::sin(r0.yaw), r0.yaw, r0.v,
               r0.steer);
  double prev_v = r0.v, prev_steer = r0.steer;

  const double dt = tc.sim_dt_s;
  const int total_ticks = static_cast<int>(std::ceil((ref.duration() + tc.settle_s) / dt - 1e-9));
  double sum = 0.0, sum2 = 0.0, cross = 0.0;
  int run = 0;
  for (int i = 0; i <= total_ticks; ++i) {
    const double t = i * dt;
    const ReferenceState rt = ref.at(t + lead_s);
    const PlantState s = plant->measure();
    const double err = std::hypot(s.x - rt.x, s.y - rt.y);
    if (!std::isfinite(err) || err > tc.divergence_m) {
      const int rest = total_ticks + 1 - i;  // this tick and the ones not run count at the bound
      sum += rest * tc.divergence_m;
      sum2 += rest * tc.divergence_m * tc.divergence_m;
      r.error_max_m = std::max(r.error_max_m, tc.divergence_m);
      r.status = PlanStatus::kTrackingDiverged;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "tracking error %.3f m exceeds tracking.divergence_m %.3g m at t = %.2f s", err,
                    tc.divergence_m, t);
      r.message = buf;
      r.final_position_error_m = err;
      break;
    }
    sum += err;
    sum2 += err * err;
    r.error_max_m = std::max(r.error_max_m, err);
    cross += ref.distance_to_path(s.x, s.y, t);
    ++run;
    r.final_position_error_m = err;
    r.final_yaw_error_rad = std::abs(wrap_angle(s.yaw - rt.yaw));
    if (keep_log)
      r.log.push_back({t, s.x, s.y, s.z, wrap_angle(s.yaw), s.v, s.steer, rt.x, rt.y, err});
    if (i == total_ticks) break;
    if (i % 100 == 99 && budget.exhausted()) {
      r.status = PlanStatus::kTimeout;
      char buf[128];
      std::snprintf(buf, sizeof buf,
                    "tracking stopped at t = %.2f s: the pair's %.3g s CPU-time budget ran out", t,
                    max_cpu_s);
      r.message = buf;
      break;
    }

    // Control: the MPC plans in the plane from the measured pose.
    const MpcCommand cmd =
        mpc.solve(s.x + noise(tc.noise_position_m), s.y + noise(tc.noise_position_m),
                  s.yaw + noise(tc.noise_yaw_rad), t, ref, prev_v, prev_steer);
    prev_v = cmd.v;
    prev_steer = cmd.steer;
    // The robot's drive converts the planar commands with its measured attitude: body speed
    // v / cos(phi_x), steering for the planar curvature (kappa_planar = tan(steer) cos(xi) /
    // (L cos(phi_x))); its speed loop compensates the measured pitch.
    const double v_set = cmd.v / s.cos_phi_x + noise(tc.noise_speed_mps);
    const double steer_set =
        std::atan(std::tan(cmd.steer) * s.cos_phi_x / s.cos_xi) + noise(tc.noise_steer_rad);
    MotorCommand u;
    u.accel =
        cmd.accel / s.cos_phi_x + tc.speed_gain_per_s * (v_set - s.v) + kGravity * s.sin_vphi_x;
    u.steer_setpoint = steer_set;
    plant->step(u, dt);
  }
  const int n = r.status == PlanStatus::kTimeout ? std::max(run, 1) : total_ticks + 1;
  r.ticks = run;
  r.error_mean_m = sum / n;
  r.error_rmse_m = std::sqrt(sum2 / n);
  r.cross_track_mean_m = run > 0 ? cross / run : 0.0;
  const PlantStats ps = plant->stats();
  r.unknown_contacts = ps.unknown_contacts;
  r.physics_steps = ps.physics_steps;
  r.wheel_steps_airborne = ps.wheel_steps_airborne;
  r.wheel_steps_sliding = ps.wheel_steps_sliding;
  r.mpc_constrained = mpc.stats().constrained;
  r.mpc_failures = mpc.stats().failures;
  r.mpc_ms_mean = mpc.stats().mean_ms();
  r.mpc_ms_max = mpc.stats().max_ms;
  r.simulated_s = run * dt;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (r.status == PlanStatus::kOk) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "tracked: mean error %.4f m, max %.4f m", r.error_mean_m,
                  r.error_max_m);
    r.message = buf;
  }
  return r;
}

}  // namespace uneven::tracking
