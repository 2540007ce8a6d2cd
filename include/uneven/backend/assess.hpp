#pragma once
/// Dense assessment of a trajectory on the terrain (CONTRACT.md section 8): resampled every
/// 0.01 s with the full terrain model, whatever model planned it.
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::backend {

/// How far a returned trajectory may exceed each limit on the dense re-check, relative to the
/// limit: beyond it a plan is `infeasible` (the constraint samples cannot see between them).
constexpr double kDenseTolerance = 0.02;
/// The dense re-check's spacing [s]: samples every this often and at the end.
constexpr double kDenseStep_s = 0.01;

struct Assessment {
  double duration_s = 0.0, length_m = 0.0;
  double kappa_mean = 0.0,
         kappa_max = 0.0;  ///< |omega_z / v_x| over samples with |v_x| > 0.05 [1/m]
  double max_vx = 0.0, max_ax = 0.0, max_ay = 0.0;  ///< body frame, gravity included [m/s, m/s^2]
  double min_cos_xi = 1.0, max_sigma = 0.0;
  double nonholonomic_max_mps = 0.0;  ///< max |x' sin(yaw) - y' cos(yaw)|
  /// Relative violations, floored at 0: v_x / v_max - 1, |a_x| / a_lon - 1, |a_y| / a_lat - 1,
  /// |kappa| / kappa_max - 1, (c_min - cos xi) / c_min, sigma / sigma_max - 1.
  double viol_speed = 0.0, viol_lon = 0.0, viol_lat = 0.0, viol_curvature = 0.0,
         viol_attitude = 0.0, viol_roughness = 0.0;
  bool left_map = false;  ///< some sample lies outside the map (counts as violation 1)
  double max_rel_violation() const;
  /// "speed 0.012, lateral 0.03" for the violated limits, or "none".
  std::string violated() const;
};

/// One dense sample: the trajectory's state and its terrain-coupled quantities (full model).
struct DenseSample {
  double t, x, y, z, yaw;    ///< [s, m, m, m, rad]; yaw wrapped to [-pi, pi)
  double vx, ax, ay, kappa;  ///< body frame: signed speed (< 0 reversing), accelerations (gravity
                             ///< included), curvature
  double cos_xi, sigma;
  double nonholonomic;  ///< x' sin(yaw) - y' cos(yaw) [m/s]
  bool on_map;
};

/// The terrain-coupled quantities of each sample (full model). kappa is 0 where |v_x| <= 0.05 m/s.
std::vector<DenseSample> dense_samples(const std::vector<KinematicSample>& samples,
                                       const mapping::TerrainMap& map);
/// Samples every `dt` seconds and at the end.
std::vector<DenseSample> dense_samples(const Trajectory& trajectory, const mapping::TerrainMap& map,
                                       double dt = kDenseStep_s);

/// Metrics and limit violations over the samples; their dense samples into `dense` when given.
Assessment assess(const std::vector<KinematicSample>& samples, const mapping::TerrainMap& map,
                  const config::BackEndOptions& config, std::vector<DenseSample>* dense = nullptr);
/// Resamples every `dt` seconds (and at the end).
Assessment assess(const Trajectory& trajectory, const mapping::TerrainMap& map,
                  const config::BackEndOptions& config, double dt = kDenseStep_s);

}  // namespace uneven::backend
