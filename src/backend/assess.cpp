#include "uneven/backend/assess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "uneven/core/types.hpp"

namespace uneven::backend {

double Assessment::max_rel_violation() const {
  return std::max({viol_speed, viol_lon, viol_lat, viol_curvature, viol_attitude, viol_roughness,
                   left_map ? 1.0 : 0.0});
}

std::string Assessment::violated() const {
  std::string s;
  char buf[64];
  const std::pair<const char*, double> items[] = {
      {"speed", viol_speed},         {"longitudinal", viol_lon},  {"lateral", viol_lat},
      {"curvature", viol_curvature}, {"attitude", viol_attitude}, {"roughness", viol_roughness}};
  for (const auto& [name, v] : items)
    if (v > 0.0) {
      std::snprintf(buf, sizeof buf, "%s%s %.3g", s.empty() ? "" : ", ", name, v);
      s += buf;
    }
  if (left_map) s += std::string(s.empty() ? "" : ", ") + "leaves the map";
  return s.empty() ? "none" : s;
}

std::vector<DenseSample> dense_samples(const std::vector<KinematicSample>& samples,
                                       const mapping::TerrainMap& map) {
  std::vector<DenseSample> out;
  out.reserve(samples.size());
  for (const KinematicSample& k : samples) {
    const double ct = std::cos(k.yaw), st = std::sin(k.yaw);
    DenseSample d{k.t, k.x, k.y, 0.0, wrap_angle(k.yaw),     0,    0,
                  0,   0,   1.0, 0.0, k.vx * st - k.vy * ct, false};
    mapping::TerrainSample ts;
    if (map.sample(k.x, k.y, k.yaw, ts)) {
      d.on_map = true;
      d.z = ts.z;
      // Signed: negative when reversing (the velocity points against the heading).
      const double sign = k.vx * ct + k.vy * st < 0.0 ? -1.0 : 1.0;
      d.vx = sign * std::hypot(k.vx, k.vy) / ts.cos_phi_x;
      const double at = k.ax * ct + k.ay * st, an = -k.ax * st + k.ay * ct;
      d.ax = at / ts.cos_phi_x + kGravity * ts.sin_vphi_x;
      d.ay = an / ts.cos_phi_y + kGravity * ts.sin_vphi_y;
      d.kappa = std::abs(d.vx) > 0.05 ? (k.yaw_rate / ts.cos_xi) / d.vx : 0.0;
      d.cos_xi = ts.cos_xi;
      d.sigma = ts.sigma;
    }
    out.push_back(d);
  }
  return out;
}

std::vector<DenseSample> dense_samples(const Trajectory& tr, const mapping::TerrainMap& map,
                                       double dt) {
  return dense_samples(sample_kinematics(tr, dt), map);
}

Assessment assess(const std::vector<KinematicSample>& kinematics, const mapping::TerrainMap& map,
                  const config::BackEndOptions& cfg, std::vector<DenseSample>* dense) {
  Assessment a;
  const auto& lim = cfg.limits;
  const double kappa_max = std::tan(cfg.vehicle.max_steer_rad) / cfg.vehicle.wheelbase_m;
  a.duration_s = kinematics.empty() ? 0.0 : kinematics.back().t - kinematics.front().t;
  double kappa_sum = 0.0;
  int kappa_count = 0;
  auto samples = dense_samples(kinematics, map);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const DenseSample& d = samples[i];
    if (i > 0) a.length_m += std::hypot(d.x - samples[i - 1].x, d.y - samples[i - 1].y);
    a.nonholonomic_max_mps = std::max(a.nonholonomic_max_mps, std::abs(d.nonholonomic));
    if (!d.on_map) {
      a.left_map = true;
      continue;
    }
    const double speed = std::abs(d.vx);
    a.max_vx = std::max(a.max_vx, speed);
    a.max_ax = std::max(a.max_ax, std::abs(d.ax));
    a.max_ay = std::max(a.max_ay, std::abs(d.ay));
    a.min_cos_xi = std::min(a.min_cos_xi, d.cos_xi);
    a.max_sigma = std::max(a.max_sigma, d.sigma);
    a.viol_speed = std::max(a.viol_speed, speed / lim.v_max_mps - 1.0);
    a.viol_lon = std::max(a.viol_lon, std::abs(d.ax) / lim.a_lon_mps2 - 1.0);
    a.viol_lat = std::max(a.viol_lat, std::abs(d.ay) / lim.a_lat_mps2 - 1.0);
    a.viol_attitude = std::max(a.viol_attitude, (lim.c_min - d.cos_xi) / lim.c_min);
    a.viol_roughness = std::max(a.viol_roughness, d.sigma / lim.sigma_max - 1.0);
    if (speed > 0.05) {
      const double kappa = std::abs(d.kappa);
      kappa_sum += kappa;
      ++kappa_count;
      a.kappa_max = std::max(a.kappa_max, kappa);
      a.viol_curvature = std::max(a.viol_curvature, kappa / kappa_max - 1.0);
    }
  }
  a.kappa_mean = kappa_count > 0 ? kappa_sum / kappa_count : 0.0;
  for (double* v : {&a.viol_speed, &a.viol_lon, &a.viol_lat, &a.viol_curvature, &a.viol_attitude,
                    &a.viol_roughness})
    *v = std::max(0.0, *v);
  if (dense) *dense = std::move(samples);
  return a;
}

Assessment assess(const Trajectory& tr, const mapping::TerrainMap& map,
                  const config::BackEndOptions& cfg, double dt) {
  return assess(sample_kinematics(tr, dt), map, cfg);
}

}  // namespace uneven::backend
