#include "uneven/config/config.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/config/loader.hpp"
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

FrontEndOptions front_end_options(const Config& c) { return {c.vehicle, c.frontend}; }
BackEndOptions back_end_options(const Config& c) { return {c.vehicle, c.limits, c.backend}; }
TrackingOptions tracking_options(const Config& c) {
  return {c.vehicle, c.limits, c.mapping, c.tracking};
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
  // Each key's own range is its schema row's; what follows relates several keys.
  check_ranges(c);

  const auto& m = c.mapping;
  if (m.bounds) validate_bounds(c, *m.bounds);
  const auto& cb = m.crop_box;
  if (cb && !((*cb)[1] > (*cb)[0] && (*cb)[3] > (*cb)[2] && (*cb)[5] > (*cb)[4]))
    fail(c, "mapping.crop_box", "[" + format_double((*cb)[0]) + ", ...]",
         "[x_min, x_max, y_min, y_max, z_min, z_max] with each min < max");

  const auto& f = c.frontend;
  if (f.planner == FrontEndKind::kHybridAStar && f.state_space == StateSpaceKind::kReedsShepp)
    fail(c, "frontend.state_space", "reeds_shepp",
         "dubins with frontend.planner = hybrid_astar (its primitives drive forward; Reeds-Shepp "
         "curves, the default, are for the OMPL planners): add --set frontend.state_space=dubins");
  if (f.hybrid_steer_samples % 2 == 0)
    fail(c, "frontend.hybrid_steer_samples", std::to_string(f.hybrid_steer_samples),
         parameter_range("frontend.hybrid_steer_samples")->expected);

  const auto& be = c.backend;
  if (!(be.boundary_speed_mps <= c.limits.v_max_mps))
    fail(c, "backend.boundary_speed_mps", format_double(be.boundary_speed_mps),
         "a value in [0, limits.v_max_mps]");
  if (!(be.phr_rho_max >= be.phr_rho_init))
    fail(c, "backend.phr_rho_max", format_double(be.phr_rho_max),
         "a value >= backend.phr_rho_init");

  const TrackingConfig& tr = c.tracking;
  {
    // Whole physics steps per control period, so that the plant's clock meets the controller's.
    const double steps = tr.physics_hz * tr.sim_dt_s;
    if (!(std::abs(steps - std::round(steps)) < 1e-6 && std::round(steps) >= 1.0 &&
          steps <= 1000.0))
      fail(c, "tracking.physics_hz", format_double(tr.physics_hz),
           "a whole multiple of 1 / tracking.sim_dt_s (" + format_double(1.0 / tr.sim_dt_s) +
               " Hz), at most 1000 steps per control period");
  }
}

}  // namespace uneven::config
