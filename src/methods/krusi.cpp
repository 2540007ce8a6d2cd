#include "uneven/methods/krusi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "uneven/backend/offset_graph.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/frontend/krusi_search.hpp"

namespace uneven::methods {

std::vector<double> curvature_limited_speeds(const Path& v, double v_max, double a_lat,
                                             double accel, double v_end) {
  const std::size_t n = v.size();
  std::vector<double> speed(n, v_max);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double k = backend::menger_curvature(v[i - 1], v[i], v[i + 1]);
    if (k > 1e-9) speed[i] = std::min(v_max, std::sqrt(a_lat / k));
  }
  speed.front() = speed.back() = std::min(v_end, v_max);
  auto dist = [&v](std::size_t i) { return std::hypot(v[i].x - v[i - 1].x, v[i].y - v[i - 1].y); };
  for (std::size_t i = 1; i < n; ++i)
    speed[i] = std::min(speed[i], std::sqrt(speed[i - 1] * speed[i - 1] + 2 * accel * dist(i)));
  for (std::size_t i = n - 1; i-- > 0;)
    speed[i] = std::min(speed[i], std::sqrt(speed[i + 1] * speed[i + 1] + 2 * accel * dist(i + 1)));
  return speed;
}

namespace {

/// A point of the Hermite curve through the vertices: position, unit tangent, curvature, and
/// the profile's speed there.
struct CurveSample {
  double x, y, tx, ty, kappa, s, v;
};

/// The cubic Hermite curve through the vertices (tangents of the chord's length along each
/// vertex heading), sampled finely, with arc length and the vertex speeds interpolated in it.
std::vector<CurveSample> hermite_curve(const Path& v, const std::vector<double>& speed) {
  constexpr int kPerEdge = 100;
  std::vector<CurveSample> out;
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const double len = std::hypot(v[i + 1].x - v[i].x, v[i + 1].y - v[i].y);
    const double m0x = len * std::cos(v[i].yaw), m0y = len * std::sin(v[i].yaw);
    const double m1x = len * std::cos(v[i + 1].yaw), m1y = len * std::sin(v[i + 1].yaw);
    for (int k = (i == 0 ? 0 : 1); k <= kPerEdge; ++k) {
      const double u = static_cast<double>(k) / kPerEdge, u2 = u * u, u3 = u2 * u;
      const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                   h11 = u3 - u2;
      const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u,
                   d11 = 3 * u2 - 2 * u;
      const double e00 = 12 * u - 6, e10 = 6 * u - 4, e01 = -12 * u + 6, e11 = 6 * u - 2;
      const double x = h00 * v[i].x + h10 * m0x + h01 * v[i + 1].x + h11 * m1x;
      const double y = h00 * v[i].y + h10 * m0y + h01 * v[i + 1].y + h11 * m1y;
      const double dx = d00 * v[i].x + d10 * m0x + d01 * v[i + 1].x + d11 * m1x;
      const double dy = d00 * v[i].y + d10 * m0y + d01 * v[i + 1].y + d11 * m1y;
      const double ddx = e00 * v[i].x + e10 * m0x + e01 * v[i + 1].x + e11 * m1x;
      const double ddy = e00 * v[i].y + e10 * m0y + e01 * v[i + 1].y + e11 * m1y;
      const double n = std::max(1e-12, std::hypot(dx, dy));
      if (!out.empty()) s += std::hypot(x - out.back().x, y - out.back().y);
      out.push_back({x, y, dx / n, dy / n, (dx * ddy - dy * ddx) / (n * n * n), s,
                     speed[i] + u * (speed[i + 1] - speed[i])});
    }
  }
  return out;
}

/// Kinematics every `dt` along the Hermite curve at the profile's speed: heading along the
/// tangent, yaw rate v kappa, acceleration along the tangent plus v^2 kappa across it.
std::vector<KinematicSample> time_along(const Path& v, const std::vector<double>& speed,
                                        double dt) {
  const std::vector<CurveSample> c = hermite_curve(v, speed);
  std::vector<KinematicSample> out;
  double s = 0.0, t = 0.0, yaw = v.front().yaw;
  std::size_t j = 0;
  for (;;) {
    while (j + 2 < c.size() && c[j + 1].s < s) ++j;
    const CurveSample& a = c[j];
    const CurveSample& b = c[j + 1];
    const double w = b.s > a.s ? std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0) : 0.0;
    auto mix = [w](double p, double q) { return p + w * (q - p); };
    const double sp = std::max(1e-3, mix(a.v, b.v)), kappa = mix(a.kappa, b.kappa);
    const double tx = mix(a.tx, b.tx), ty = mix(a.ty, b.ty), tn = std::hypot(tx, ty);
    // dv/dt = dv/ds v along the curve, from the speeds of the two samples.
    const double along = b.s > a.s ? (b.v - a.v) / (b.s - a.s) * sp : 0.0;
    yaw += wrap_angle(std::atan2(ty, tx) - yaw);
    const double ux = tx / tn, uy = ty / tn;
    out.push_back({t, mix(a.x, b.x), mix(a.y, b.y), yaw, sp * ux, sp * uy,
                   along * ux - sp * sp * kappa * uy, along * uy + sp * sp * kappa * ux,
                   sp * kappa});
    if (s >= c.back().s) break;
    s = std::min(c.back().s, s + sp * dt);
    t += dt;
  }
  return out;
}

frontend::KrusiSearchOptions search_options(const config::Config& c) {
  frontend::KrusiSearchOptions o;
  o.curves = config::front_end_options(c);
  o.curves.frontend.state_space = config::StateSpaceKind::kDubins;  // forward, as theirs
  const config::KrusiConfig& k = c.methods.krusi;
  o.connect_iterations = k.connect_iterations;
  o.max_iterations = k.max_iterations;
  o.tube_m = k.tube_m;
  o.density_window = k.density_window;
  o.density_threshold = k.density_threshold;
  return o;
}

class KrusiMethod final : public Method {
 public:
  KrusiMethod(const config::Config& config, const mapping::TerrainMap& map)
      : map_(map),
        config_(config.methods.krusi),
        back_end_(config::back_end_options(config)),
        search_(frontend::make_krusi_search(search_options(config), map)),
        checker_(map, config.frontend.occupancy, config.frontend.require_standstill) {
    const double kappa_limit = std::tan(config.vehicle.max_steer_rad) / config.vehicle.wheelbase_m;
    kappa_limit_ = kappa_limit;
    offsets_.spacing_m = config_.offset_spacing_m;
    offsets_.offsets_per_side = config_.offsets_per_side;
    offsets_.initial_offset_m = config_.offset_initial_m;
    offsets_.iterations = config_.offset_iterations;
    offsets_.kappa_max = kappa_limit;
    offsets_.weight_curvature = config_.weight_curvature;
    offsets_.weight_roughness = config_.weight_roughness;
    offsets_.check_step_m = config.frontend.check_step_cells * map.spec().xy_resolution;
  }
  const char* name() const override { return "krusi"; }

  MethodResult plan(const PosePair& pair, std::uint64_t seed) const override {
    MethodResult r;
    const Stopwatch clock;
    frontend::FrontEndResult search = search_->plan(pair.start, pair.goal, seed);
    r.front_end_ms = r.plan_ms = clock.ms();
    if (search.status != PlanStatus::kOk) {
      r.status = search.status;
      r.message = search.message;
      return r;
    }
    const frontend::PoseChecker& checker = checker_;
    const mapping::TerrainMap& map = map_;
    const backend::OffsetGraphResult opt = backend::optimize_offsets(
        search.path, offsets_,
        [&checker](const Pose2& p) { return checker.valid(p.x, p.y, p.yaw); },
        [&map](const Pose2& p) {
          mapping::TerrainSample s;
          return map.sample(p.x, p.y, p.yaw, s) ? s.sigma : 0.0;
        });
    r.cost_initial = opt.cost_initial;
    r.cost_final = opt.cost_final;
    const Path& v = opt.vertices;
    r.path = v;
    // Its curvature by arc length: the discrete curvature at each vertex over half of each edge.
    MethodResult::PathCurvature pc;
    double weighted = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i)
      pc.length_m += std::hypot(v[i].x - v[i - 1].x, v[i].y - v[i - 1].y);
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const double k = backend::menger_curvature(v[i - 1], v[i], v[i + 1]);
      const double ds = 0.5 * (std::hypot(v[i].x - v[i - 1].x, v[i].y - v[i - 1].y) +
                               std::hypot(v[i + 1].x - v[i].x, v[i + 1].y - v[i].y));
      weighted += k * ds;
      pc.kappa_max = std::max(pc.kappa_max, k);
    }
    pc.kappa_mean = pc.length_m > 0.0 ? weighted / pc.length_m : 0.0;
    pc.violation = std::max(0.0, pc.kappa_max / kappa_limit_ - 1.0);
    if (config_.speed_profile == config::SpeedProfile::kNone) {
      r.plan_ms = clock.ms();
      r.back_end_ms = r.plan_ms - r.front_end_ms;
      r.untimed = pc;
      r.status =
          pc.violation > backend::kDenseTolerance ? PlanStatus::kInfeasible : PlanStatus::kOk;
      if (r.status != PlanStatus::kOk)
        r.message = "the path's curvature exceeds the vehicle's limit";
      return r;
    }
    // This tool's addition: a smooth curve through the vertices (cubic Hermite, tangents along
    // the vertex headings), timed by a curvature-limited speed profile along its arc length.
    // Planned in the plane at most c_min v_max, so that the body-frame speed (the planar one over
    // the cosine of the pitch) stays within v_max on any slope the map lets the robot on.
    const config::LimitsConfig& lim = back_end_.limits;
    const std::vector<double> speed =
        curvature_limited_speeds(v, lim.c_min * lim.v_max_mps, lim.a_lat_mps2, 0.1 * lim.a_lon_mps2,
                                 back_end_.backend.boundary_speed_mps);
    r.kinematics = time_along(v, speed, backend::kDenseStep_s);
    r.plan_ms = clock.ms();
    r.back_end_ms = r.plan_ms - r.front_end_ms;
    assess_output(r, map_, back_end_);
    return r;
  }

 private:
  const mapping::TerrainMap& map_;
  config::KrusiConfig config_;
  config::BackEndOptions back_end_;
  std::unique_ptr<frontend::FrontEnd> search_;
  frontend::PoseChecker checker_;
  backend::OffsetGraphOptions offsets_;
  double kappa_limit_ = 0.0;
};

}  // namespace

std::unique_ptr<Method> make_krusi(const config::Config& config, const mapping::TerrainMap& map) {
  return std::make_unique<KrusiMethod>(config, map);
}

}  // namespace uneven::methods
