#include "uneven/methods/krusi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "uneven/backend/offset_graph.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/frontend/krusi_search.hpp"

namespace uneven::methods {

std::vector<CurvePoint> bspline_curve(const Path& v, int per_edge) {
  std::vector<CurvePoint> out;
  const std::size_t n = v.size();
  if (n < 2) {
    if (n == 1) out.push_back({v[0].x, v[0].y, std::cos(v[0].yaw), std::sin(v[0].yaw), 0.0, 0.0});
    return out;
  }
  // Control points with a phantom at each end (2 P0 - P1): the curve starts at P0 along P1 - P0
  // with zero curvature, and ends likewise.
  auto control = [&v, n](std::ptrdiff_t i, bool y) {
    auto at = [&](std::size_t k) { return y ? v[k].y : v[k].x; };
    if (i < 0) return 2 * at(0) - at(1);
    if (i >= static_cast<std::ptrdiff_t>(n)) return 2 * at(n - 1) - at(n - 2);
    return at(static_cast<std::size_t>(i));
  };
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const auto k = static_cast<std::ptrdiff_t>(i);
    for (int j = (i == 0 ? 0 : 1); j <= per_edge; ++j) {
      const double u = static_cast<double>(j) / per_edge, u2 = u * u, u3 = u2 * u, w = 1 - u;
      const double b[4] = {w * w * w / 6, (3 * u3 - 6 * u2 + 4) / 6,
                           (-3 * u3 + 3 * u2 + 3 * u + 1) / 6, u3 / 6};
      const double d[4] = {-0.5 * w * w, 1.5 * u2 - 2 * u, -1.5 * u2 + u + 0.5, 0.5 * u2};
      const double e[4] = {w, 3 * u - 2, -3 * u + 1, u};
      double p[2] = {0, 0}, dp[2] = {0, 0}, ddp[2] = {0, 0};
      for (int c = 0; c < 4; ++c)
        for (int axis = 0; axis < 2; ++axis) {
          const double q = control(k - 1 + c, axis == 1);
          p[axis] += b[c] * q;
          dp[axis] += d[c] * q;
          ddp[axis] += e[c] * q;
        }
      const double norm = std::max(1e-12, std::hypot(dp[0], dp[1]));
      if (!out.empty()) s += std::hypot(p[0] - out.back().x, p[1] - out.back().y);
      out.push_back({p[0], p[1], dp[0] / norm, dp[1] / norm,
                     (dp[0] * ddp[1] - dp[1] * ddp[0]) / (norm * norm * norm), s});
    }
  }
  return out;
}

std::vector<double> curvature_limited_speeds(const std::vector<CurvePoint>& c, double v_max,
                                             double a_lat, double accel, double v_end) {
  const std::size_t n = c.size();
  std::vector<double> speed(n, v_max);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(c[i].kappa) > 1e-9)
      speed[i] = std::min(v_max, std::sqrt(a_lat / std::abs(c[i].kappa)));
  if (n == 0) return speed;
  speed.front() = std::min(speed.front(), v_end);
  speed.back() = std::min(speed.back(), v_end);
  for (std::size_t i = 1; i < n; ++i)
    speed[i] = std::min(speed[i],
                        std::sqrt(speed[i - 1] * speed[i - 1] + 2 * accel * (c[i].s - c[i - 1].s)));
  for (std::size_t i = n - 1; i-- > 0;)
    speed[i] = std::min(speed[i],
                        std::sqrt(speed[i + 1] * speed[i + 1] + 2 * accel * (c[i + 1].s - c[i].s)));
  return speed;
}

namespace {

/// Kinematics every `dt` along the curve at the profile's speed: heading along the tangent, yaw
/// rate v kappa, acceleration along the tangent plus v^2 kappa across it.
std::vector<KinematicSample> time_along(const std::vector<CurvePoint>& c,
                                        const std::vector<double>& speed, double dt) {
  std::vector<KinematicSample> out;
  double s = 0.0, t = 0.0, yaw = std::atan2(c.front().ty, c.front().tx);
  std::size_t j = 0;
  for (;;) {
    while (j + 2 < c.size() && c[j + 1].s < s) ++j;
    const CurvePoint& a = c[j];
    const CurvePoint& b = c[j + 1];
    const double w = b.s > a.s ? std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0) : 0.0;
    auto mix = [w](double p, double q) { return p + w * (q - p); };
    const double va = speed[j], vb = speed[j + 1];
    const double sp = std::max(1e-3, mix(va, vb)), kappa = mix(a.kappa, b.kappa);
    const double tx = mix(a.tx, b.tx), ty = mix(a.ty, b.ty), tn = std::hypot(tx, ty);
    // dv/dt = dv/ds v along the curve, from the speeds of the two samples.
    const double along = b.s > a.s ? (vb - va) / (b.s - a.s) * sp : 0.0;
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
    // This tool's addition: the cubic B-spline of the vertices (a curve through them would have
    // to inflect between the alternating offsets the graph makes, at 2-3 x their discrete
    // curvature), timed by a curvature-limited speed profile along its arc length. Planned in
    // the plane at most c_min v_max, so that the body-frame speed (the planar one over the
    // cosine of the pitch) stays within v_max on any slope the map lets the robot on.
    const config::LimitsConfig& lim = back_end_.limits;
    const std::vector<CurvePoint> curve = bspline_curve(v, 100);
    const std::vector<double> speed =
        curvature_limited_speeds(curve, lim.c_min * lim.v_max_mps, lim.a_lat_mps2,
                                 0.1 * lim.a_lon_mps2, back_end_.backend.boundary_speed_mps);
    r.kinematics = time_along(curve, speed, backend::kDenseStep_s);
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
