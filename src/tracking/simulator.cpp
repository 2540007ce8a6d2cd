#include "uneven/tracking/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/mapping/query.hpp"

namespace uneven::tracking {

namespace {

/// The planner's fit parameters, except that a contact needs a plane: with fewer than three
/// points in general position the ground is taken as unseen and flat (the authors' profile
/// fits single points, which gives a vertical "normal" that would stop the robot dead at every
/// gap in the scan).
config::MappingConfig contact_fit(config::MappingConfig m) {
  m.min_points = std::max(3, m.min_points);
  return m;
}

}  // namespace

Ground::Ground(const std::vector<Point3>& points, const config::MappingConfig& mapping)
    : index_(std::make_unique<mapping::PointIndex>(points,
                                                   std::max(0.05, 0.5 * mapping.ellipsoid[0]))),
      fitter_(std::make_unique<mapping::PlaneFitter>(*index_, contact_fit(mapping))) {}

Simulator::Simulator(const mapping::PlaneFitter& ground, const config::TrackingOptions& config)
    : ground_(ground),
      vehicle_(config.vehicle),
      limits_(config.limits),
      substeps_(config.tracking.sim_substeps) {}

Contact Simulator::contact(double x, double y, double yaw) {
  if (have_last_ && x == last_x_ && y == last_y_ && yaw == last_yaw_) return last_;
  ground_.gather_column(x, y, ws_);
  const mapping::PlaneFit fit = ground_.fit(x, y, yaw, ws_);
  Contact c;
  c.known = !fit.unknown;
  c.z = fit.z;
  if (fit.unknown) {
    ++unknown_contacts_;
  } else {
    mapping::TerrainSample s;
    s.a = fit.a;
    s.b = fit.b;
    s.c = fit.c;
    mapping::terrain_factors(yaw, s);
    c.cos_phi_x = s.cos_phi_x;
    c.sin_vphi_x = s.sin_vphi_x;
    c.cos_xi = s.cos_xi;
    c.sigma = fit.sigma;
  }
  have_last_ = true;
  last_x_ = x;
  last_y_ = y;
  last_yaw_ = yaw;
  last_ = c;
  return c;
}

double steer_servo(double steer, double setpoint, double h, const config::VehicleConfig& vehicle) {
  const double max_steer = vehicle.max_steer_rad, max_rate = vehicle.max_steer_rate_radps;
  const double target = std::clamp(setpoint, -max_steer, max_steer);
  const double rate =
      vehicle.steer_lag_s > 0.0 ? (target - steer) / vehicle.steer_lag_s : (target - steer) / h;
  return std::clamp(steer + std::clamp(rate, -max_rate, max_rate) * h, -max_steer, max_steer);
}

void Simulator::step(VehicleState& s, const MotorCommand& u, double dt) {
  const double h = dt / substeps_;
  for (int i = 0; i < substeps_; ++i) {
    const Contact c = contact(s.x, s.y, s.yaw);
    const double accel =
        std::clamp(u.accel, -limits_.a_lon_mps2, limits_.a_lon_mps2) - kGravity * c.sin_vphi_x;
    const double v0 = s.v;
    s.v = u.brake ? 0.0 : std::clamp(s.v + accel * h, -limits_.v_max_mps, limits_.v_max_mps);
    s.steer = steer_servo(s.steer, u.steer_setpoint, h, vehicle_);
    // Trapezoidal speed over the substep; yaw at the midpoint.
    const double v = 0.5 * (v0 + s.v);
    const double yaw_rate = v * std::tan(s.steer) / vehicle_.wheelbase_m * c.cos_xi;
    const double yaw_mid = s.yaw + 0.5 * yaw_rate * h;
    s.x += v * c.cos_phi_x * std::cos(yaw_mid) * h;
    s.y += v * c.cos_phi_x * std::sin(yaw_mid) * h;
    s.yaw += yaw_rate * h;
  }
}

}  // namespace uneven::tracking
