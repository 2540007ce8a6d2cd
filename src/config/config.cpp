#include "uneven/config/config.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

namespace uneven::config {

int yaw_cell_count(const MappingConfig& m) {
  return m.yaw_layout == YawLayout::kReference ? 64 : m.yaw_cells;
}

double yaw_resolution(const MappingConfig& m) {
  return m.yaw_layout == YawLayout::kReference ? 0.1 : kTwoPi / m.yaw_cells;
}

double plane_fit_reach(const MappingConfig& m) {
  const double axis = std::max({m.ellipsoid[0], m.ellipsoid[1], m.ellipsoid[2]});
  return axis + std::abs(m.forward_offset_m) + m.xy_resolution;
}

double yaw_origin(const MappingConfig& m) {
  // The authors' 64 cells of 0.1 rad start half a cell below -pi (DESIGN.md 2.1).
  return m.yaw_layout == YawLayout::kReference ? -(kPi + 0.025) : -kPi;
}

namespace {

std::string origin_of(const Config& c, const std::string& key) {
  const auto it = c.sources.find(key);
  return it == c.sources.end() ? "default" : it->second;
}

[[noreturn]] void fail(const Config& c, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw InputError(origin_of(c, key) + ": " + key + " = " + value + ": expected " + expected);
}

void require_positive(const Config& c, const std::string& key, double v) {
  if (!(v > 0.0)) fail(c, key, format_double(v), "a value > 0");
}

void validate_bounds(const Config& c, const std::array<double, 4>& b) {
  const MappingConfig& m = c.mapping;
  const std::string bounds_text = "[" + format_double(b[0]) + ", " + format_double(b[1]) + ", " +
                                  format_double(b[2]) + ", " + format_double(b[3]) + "]";
  if (!(b[1] > b[0] && b[3] > b[2]))
    fail(c, "mapping.bounds", bounds_text, "x_min < x_max and y_min < y_max (an area > 0)");
  for (int axis = 0; axis < 2; ++axis) {
    const double cells = (b[2 * axis + 1] - b[2 * axis]) / m.xy_resolution;
    if (std::abs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells))
      fail(c, "mapping.bounds", bounds_text,
           "extents that are whole multiples of mapping.xy_resolution (" +
               format_double(m.xy_resolution) + ")");
    if (cells > 20000.0)
      fail(c, "mapping.bounds", bounds_text,
           "at most 20000 cells per axis at mapping.xy_resolution " +
               format_double(m.xy_resolution));
  }
}

}  // namespace

void validate(const Config& c) {
  const auto& v = c.vehicle;
  require_positive(c, "vehicle.wheelbase_m", v.wheelbase_m);
  if (!(v.max_steer_rad > 0.0 && v.max_steer_rad < kPi / 2))
    fail(c, "vehicle.max_steer_rad", format_double(v.max_steer_rad), "a value in (0, pi/2)");
  require_positive(c, "vehicle.max_steer_rate_radps", v.max_steer_rate_radps);
  if (!(v.steer_lag_s >= 0.0))
    fail(c, "vehicle.steer_lag_s", format_double(v.steer_lag_s), "a value >= 0");

  const auto& l = c.limits;
  require_positive(c, "limits.v_max_mps", l.v_max_mps);
  require_positive(c, "limits.a_lon_mps2", l.a_lon_mps2);
  require_positive(c, "limits.a_lat_mps2", l.a_lat_mps2);
  if (!(l.c_min > 0.0 && l.c_min <= 1.0))
    fail(c, "limits.c_min", format_double(l.c_min), "a value in (0, 1]");
  require_positive(c, "limits.sigma_max", l.sigma_max);

  const auto& m = c.mapping;
  require_positive(c, "mapping.xy_resolution", m.xy_resolution);
  if (m.bounds) validate_bounds(c, *m.bounds);
  if (m.yaw_layout == YawLayout::kPeriodic && !(m.yaw_cells >= 4 && m.yaw_cells <= 1024))
    fail(c, "mapping.yaw_cells", std::to_string(m.yaw_cells),
         "an integer in [4, 1024] (the periodic ring has resolution 2 pi / yaw_cells)");
  for (int i = 0; i < 3; ++i)
    if (!(m.ellipsoid[i] > 0.0))
      fail(c, "mapping.ellipsoid",
           format_double(m.ellipsoid[i]) + " (axis " + std::to_string(i) + ")",
           "semi-axes > 0 [m]");
  if (!(m.iterations >= 1 && m.iterations <= 20))
    fail(c, "mapping.iterations", std::to_string(m.iterations), "an integer in [1, 20]");
  if (!(m.forward_offset_m >= 0.0))
    fail(c, "mapping.forward_offset_m", format_double(m.forward_offset_m), "a value >= 0");
  require_positive(c, "mapping.sigma_scale", m.sigma_scale);
  if (!(m.min_points >= 1))
    fail(c, "mapping.min_points", std::to_string(m.min_points), "an integer >= 1");
  if (m.origin)
    for (double o : *m.origin)
      if (!(std::abs(o) <= 1e8))
        fail(c, "mapping.origin", format_double(o), "auto or [x, y, z] with |values| <= 1e8 [m]");
  const auto& cb = m.crop_box;
  if (cb && !((*cb)[1] > (*cb)[0] && (*cb)[3] > (*cb)[2] && (*cb)[5] > (*cb)[4]))
    fail(c, "mapping.crop_box", "[" + format_double((*cb)[0]) + ", ...]",
         "[x_min, x_max, y_min, y_max, z_min, z_max] with each min < max");
  if (!(m.cache_max_mb >= 0.0))
    fail(c, "mapping.cache_max_mb", format_double(m.cache_max_mb), "a size >= 0 [MB] (0 = no cap)");
  if (!(m.memory_mb > 0.0))
    fail(c, "mapping.memory_mb", format_double(m.memory_mb), "a size > 0 [MB]");
  if (!(m.tile_cells >= 1 && m.tile_cells <= 1024))
    fail(c, "mapping.tile_cells", std::to_string(m.tile_cells), "an integer in [1, 1024]");
  if (!(m.tile_yaws >= 1 && m.tile_yaws <= 1024))
    fail(c, "mapping.tile_yaws", std::to_string(m.tile_yaws), "an integer in [1, 1024]");
  if (!(m.voxel_leaf_m >= 0.0))
    fail(c, "mapping.voxel_leaf_m", format_double(m.voxel_leaf_m), "a value >= 0 (0 disables)");

  const auto& f = c.frontend;
  if (f.planner == FrontEndKind::kHybridAStar && f.state_space == StateSpaceKind::kReedsShepp)
    fail(c, "frontend.state_space", "reeds_shepp",
         "dubins with frontend.planner = hybrid_astar (its primitives drive forward; Reeds-Shepp "
         "curves, the default, are for the OMPL planners): add --set frontend.state_space=dubins");
  if (!(f.reverse_penalty >= 1.0 && f.reverse_penalty <= 100.0))
    fail(c, "frontend.reverse_penalty", format_double(f.reverse_penalty),
         "a factor in [1, 100] (reverse driving may cost more than forward, not less)");
  if (!(f.max_iterations >= 1))
    fail(c, "frontend.max_iterations", std::to_string(f.max_iterations), "an integer >= 1");
  if (!(f.refine_iterations >= 0))
    fail(c, "frontend.refine_iterations", std::to_string(f.refine_iterations), "an integer >= 0");
  require_positive(c, "frontend.time_limit_s", f.time_limit_s);
  require_positive(c, "frontend.range_m", f.range_m);
  if (!(f.iterations_per_m >= 0.0 && f.iterations_per_m <= 1e6))
    fail(c, "frontend.iterations_per_m", format_double(f.iterations_per_m),
         "a value in [0, 1e6] [1/m]");
  if (!(f.sampling_margin_m >= 0.0))
    fail(c, "frontend.sampling_margin_m", format_double(f.sampling_margin_m), "a value >= 0 [m]");
  if (!(f.goal_bias >= 0.0 && f.goal_bias <= 1.0))
    fail(c, "frontend.goal_bias", format_double(f.goal_bias), "a probability in [0, 1]");
  if (!(f.endpoint_bias >= 0.0 && f.endpoint_bias <= 1.0))
    fail(c, "frontend.endpoint_bias", format_double(f.endpoint_bias), "a probability in [0, 1]");
  if (!(f.rewire_factor > 0.0 && f.rewire_factor <= 10.0))
    fail(c, "frontend.rewire_factor", format_double(f.rewire_factor), "a value in (0, 10]");
  if (!(f.check_step_cells > 0.0 && f.check_step_cells <= 1.0))
    fail(c, "frontend.check_step_cells", format_double(f.check_step_cells),
         "a value in (0, 1] (at most one grid cell per check)");
  if (!(f.turning_radius_factor >= 1.0 && f.turning_radius_factor <= 5.0))
    fail(c, "frontend.turning_radius_factor", format_double(f.turning_radius_factor),
         "a factor in [1, 5] (the front end may not turn tighter than the vehicle)");
  if (!(f.hybrid_heading_bins >= 8 && f.hybrid_heading_bins <= 1024))
    fail(c, "frontend.hybrid_heading_bins", std::to_string(f.hybrid_heading_bins),
         "an integer in [8, 1024]");
  require_positive(c, "frontend.hybrid_cell_m", f.hybrid_cell_m);
  require_positive(c, "frontend.hybrid_step_m", f.hybrid_step_m);
  if (!(f.hybrid_steer_samples >= 3 && f.hybrid_steer_samples % 2 == 1 &&
        f.hybrid_steer_samples <= 31))
    fail(c, "frontend.hybrid_steer_samples", std::to_string(f.hybrid_steer_samples),
         "an odd integer in [3, 31] (straight ahead is always one of them)");
  if (!(f.hybrid_shot_distance_m >= 0.0))
    fail(c, "frontend.hybrid_shot_distance_m", format_double(f.hybrid_shot_distance_m),
         "a value >= 0");
  if (!(f.hybrid_max_expansions >= 1))
    fail(c, "frontend.hybrid_max_expansions", std::to_string(f.hybrid_max_expansions),
         "an integer >= 1");
  if (!(f.hybrid_steer_weight >= 0.0))
    fail(c, "frontend.hybrid_steer_weight", format_double(f.hybrid_steer_weight), "a value >= 0");
  if (!(f.hybrid_sigma_weight >= 0.0))
    fail(c, "frontend.hybrid_sigma_weight", format_double(f.hybrid_sigma_weight), "a value >= 0");

  const auto& be = c.backend;
  require_positive(c, "backend.piece_length_m", be.piece_length_m);
  if (!(be.yaw_pieces_per_piece >= 1 && be.yaw_pieces_per_piece <= 8))
    fail(c, "backend.yaw_pieces_per_piece", std::to_string(be.yaw_pieces_per_piece),
         "an integer in [1, 8]");
  require_positive(c, "backend.mean_speed_mps", be.mean_speed_mps);
  require_positive(c, "backend.time_factor", be.time_factor);
  if (!(be.boundary_speed_mps >= 0.0 && be.boundary_speed_mps <= c.limits.v_max_mps))
    fail(c, "backend.boundary_speed_mps", format_double(be.boundary_speed_mps),
         "a value in [0, limits.v_max_mps]");

  if (!(be.samples_per_piece >= 2 && be.samples_per_piece <= 128))
    fail(c, "backend.samples_per_piece", std::to_string(be.samples_per_piece),
         "an integer in [2, 128]");
  for (const auto& [key, weight] :
       {std::pair<const char*, double>{"backend.weight_jerk", be.weight_jerk},
        {"backend.weight_roughness", be.weight_roughness},
        {"backend.weight_time", be.weight_time}})
    if (!(weight >= 0.0)) fail(c, key, format_double(weight), "a weight >= 0");
  require_positive(c, "backend.curvature_delta", be.curvature_delta);
  require_positive(c, "backend.constraint_tolerance", be.constraint_tolerance);
  require_positive(c, "backend.phr_rho_init", be.phr_rho_init);
  if (!(be.phr_rho_growth >= 1.0))
    fail(c, "backend.phr_rho_growth", format_double(be.phr_rho_growth), "a factor >= 1");
  if (!(be.phr_rho_max >= be.phr_rho_init))
    fail(c, "backend.phr_rho_max", format_double(be.phr_rho_max),
         "a value >= backend.phr_rho_init");
  if (!(be.max_outer_iterations >= 1))
    fail(c, "backend.max_outer_iterations", std::to_string(be.max_outer_iterations),
         "an integer >= 1");
  if (!(be.inner_max_evaluations >= 1))
    fail(c, "backend.inner_max_evaluations", std::to_string(be.inner_max_evaluations),
         "an integer >= 1");
  if (!(be.lbfgs_memory >= 1 && be.lbfgs_memory <= 1024))
    fail(c, "backend.lbfgs_memory", std::to_string(be.lbfgs_memory), "an integer in [1, 1024]");
  require_positive(c, "backend.inner_ftol_rel", be.inner_ftol_rel);
  if (!(be.auglag_max_evaluations >= 1))
    fail(c, "backend.auglag_max_evaluations", std::to_string(be.auglag_max_evaluations),
         "an integer >= 1");
  if (!(be.dense_refinements >= 0 && be.dense_refinements <= 3))
    fail(c, "backend.dense_refinements", std::to_string(be.dense_refinements),
         "an integer in [0, 3]");
  require_positive(c, "backend.time_limit_s", be.time_limit_s);

  const TrackingConfig& tr = c.tracking;
  require_positive(c, "tracking.sim_dt_s", tr.sim_dt_s);
  if (!(tr.sim_substeps >= 1 && tr.sim_substeps <= 100))
    fail(c, "tracking.sim_substeps", std::to_string(tr.sim_substeps), "an integer in [1, 100]");
  require_positive(c, "tracking.mpc_dt_s", tr.mpc_dt_s);
  if (!(tr.mpc_horizon >= 1 && tr.mpc_horizon <= 200))
    fail(c, "tracking.mpc_horizon", std::to_string(tr.mpc_horizon), "an integer in [1, 200]");
  for (int i = 0; i < 3; ++i)
    if (!(tr.mpc_q[i] >= 0.0))
      fail(c, "tracking.mpc_q", format_double(tr.mpc_q[i]), "weights >= 0");
  for (int i = 0; i < 2; ++i) {
    if (!(tr.mpc_r[i] > 0.0)) fail(c, "tracking.mpc_r", format_double(tr.mpc_r[i]), "weights > 0");
    if (!(tr.mpc_rd[i] >= 0.0))
      fail(c, "tracking.mpc_rd", format_double(tr.mpc_rd[i]), "weights >= 0");
  }
  require_positive(c, "tracking.mpc_v_max_mps", tr.mpc_v_max_mps);
  require_positive(c, "tracking.mpc_dv_max_mps", tr.mpc_dv_max_mps);
  require_positive(c, "tracking.mpc_dsteer_max_rad", tr.mpc_dsteer_max_rad);
  if (!(tr.mpc_max_iterations >= 1))
    fail(c, "tracking.mpc_max_iterations", std::to_string(tr.mpc_max_iterations),
         "an integer >= 1");
  if (!(tr.mpc_max_evaluations >= 1))
    fail(c, "tracking.mpc_max_evaluations", std::to_string(tr.mpc_max_evaluations),
         "an integer >= 1");
  require_positive(c, "tracking.speed_gain_per_s", tr.speed_gain_per_s);
  if (!(tr.settle_s >= 0.0))
    fail(c, "tracking.settle_s", format_double(tr.settle_s), "a value >= 0");
  require_positive(c, "tracking.divergence_m", tr.divergence_m);
  for (const auto& [key, sd] :
       {std::pair<const char*, double>{"tracking.noise_position_m", tr.noise_position_m},
        {"tracking.noise_yaw_rad", tr.noise_yaw_rad},
        {"tracking.noise_speed_mps", tr.noise_speed_mps},
        {"tracking.noise_steer_rad", tr.noise_steer_rad}})
    if (!(sd >= 0.0)) fail(c, key, format_double(sd), "a standard deviation >= 0");
  require_positive(c, "tracking.physics_hz", tr.physics_hz);
  {
    // Whole physics steps per control period, so that the plant's clock meets the controller's.
    const double steps = tr.physics_hz * tr.sim_dt_s;
    if (!(std::abs(steps - std::round(steps)) < 1e-6 && std::round(steps) >= 1.0 &&
          steps <= 1000.0))
      fail(c, "tracking.physics_hz", format_double(tr.physics_hz),
           "a whole multiple of 1 / tracking.sim_dt_s (" + format_double(1.0 / tr.sim_dt_s) +
               " Hz), at most 1000 steps per control period");
  }
  require_positive(c, "tracking.friction_mu", tr.friction_mu);
  require_positive(c, "tracking.drive_force_max_n", tr.drive_force_max_n);
  if (!(tr.latency_s >= 0.0 && tr.latency_s <= 1.0))
    fail(c, "tracking.latency_s", format_double(tr.latency_s), "a value in [0, 1] s");
  require_positive(c, "tracking.mass_kg", tr.mass_kg);
  require_positive(c, "tracking.track_m", tr.track_m);
  require_positive(c, "tracking.wheel_radius_m", tr.wheel_radius_m);
  require_positive(c, "tracking.suspension_stiffness_npm", tr.suspension_stiffness_npm);
  if (!(tr.suspension_damping_ratio >= 0.0 && tr.suspension_damping_ratio <= 10.0))
    fail(c, "tracking.suspension_damping_ratio", format_double(tr.suspension_damping_ratio),
         "a value in [0, 10]");
  require_positive(c, "bench.pair_timeout_s", c.bench.pair_timeout_s);

  if (!(c.bench.jobs >= 0))
    fail(c, "bench.jobs", std::to_string(c.bench.jobs), "an integer >= 0 (0 = all cores)");
}

}  // namespace uneven::config
