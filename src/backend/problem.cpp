#include "problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "uneven/core/types.hpp"

namespace uneven::backend {

namespace {
constexpr double kSpeedEps = 1e-6;  // keeps d|v|/dv finite at rest [m^2/s^2]

/// Powers of t and the rows of the derivative basis at t (value, 1st, 2nd, 3rd).
struct Basis {
  double b[4][6];
  explicit Basis(double t) {
    double p[6] = {1, t, t * t, t * t * t, t * t * t * t, t * t * t * t * t};
    for (int k = 0; k < 6; ++k) {
      b[0][k] = p[k];
      b[1][k] = k >= 1 ? k * p[k - 1] : 0.0;
      b[2][k] = k >= 2 ? k * (k - 1) * p[k - 2] : 0.0;
      b[3][k] = k >= 3 ? k * (k - 1) * (k - 2) * p[k - 3] : 0.0;
    }
  }
};
/// The state at one constraint sample: x-y piece i at local time t_xy (position, velocity,
/// acceleration, jerk) and yaw piece yk at local time t_yaw (yaw, rate, acceleration).
struct SamplePoint {
  Basis bx, by;
  double p[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  double th[3] = {0, 0, 0};
  SamplePoint(const Eigen::MatrixXd& cxy, const Eigen::MatrixXd& cyaw, int i, double t_xy, int yk,
              double t_yaw)
      : bx(t_xy), by(t_yaw) {
    for (int order = 0; order < 4; ++order)
      for (int k = 0; k < 6; ++k)
        for (int d = 0; d < 2; ++d) p[order][d] += bx.b[order][k] * cxy(6 * i + k, d);
    for (int order = 0; order < 3; ++order)
      for (int k = 0; k < 6; ++k) th[order] += by.b[order][k] * cyaw(6 * yk + k, 0);
  }
};
}  // namespace

double time_from_tau(double tau) {
  return tau > 0.0 ? (0.5 * tau + 1.0) * tau + 1.0 : 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

double dtime_dtau(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

double tau_from_time(double t) {
  return t > 1.0 ? std::sqrt(2.0 * t - 1.0) - 1.0 : 1.0 - std::sqrt(2.0 / t - 1.0);
}

TrajectoryProblem::TrajectoryProblem(const InitialGuess& guess, const mapping::TerrainMap& map,
                                     const config::BackEndOptions& config, int samples_per_piece)
    : map_(map), cfg_(config) {
  m_ = guess.xy_pieces();
  omega_ = guess.yaw_pieces();
  k_ = samples_per_piece;
  dim_ = 2 * (m_ - 1) + (omega_ - 1) + 1;
  samples_ = m_ * (k_ + 1);
  kappa_max_ = std::tan(cfg_.vehicle.max_steer_rad) / cfg_.vehicle.wheelbase_m;

  Eigen::MatrixXd head_xy(3, 2), tail_xy(3, 2), head_yaw(3, 1), tail_yaw(3, 1);
  head_xy << guess.xy.front().transpose(), guess.start_velocity.transpose(), 0.0, 0.0;
  tail_xy << guess.xy.back().transpose(), guess.goal_velocity.transpose(), 0.0, 0.0;
  head_yaw << guess.yaw.front(), 0.0, 0.0;
  tail_yaw << guess.yaw.back(), 0.0, 0.0;
  xy_.set_conditions(head_xy, tail_xy, m_);
  yaw_.set_conditions(head_yaw, tail_yaw, omega_);

  x0_.resize(dim_);
  int p = 0;
  for (int i = 1; i < m_; ++i) {
    x0_[p++] = guess.xy[static_cast<std::size_t>(i)].x();
    x0_[p++] = guess.xy[static_cast<std::size_t>(i)].y();
  }
  for (int i = 1; i < omega_; ++i) x0_[p++] = guess.yaw[static_cast<std::size_t>(i)];
  x0_[p] = tau_from_time(guess.total_time_s);

  q_xy_.resize(2, m_ - 1);
  q_yaw_.resize(1, omega_ - 1);
  t_xy_.resize(m_);
  t_yaw_.resize(omega_);
  gd_c_xy_.resize(6 * m_, 2);
  gd_c_yaw_.resize(6 * omega_, 1);
  gd_t_xy_.resize(m_);
  gd_t_yaw_.resize(omega_);
  h_.assign(static_cast<std::size_t>(samples_), 0.0);
  g_.assign(static_cast<std::size_t>(samples_) * kIneqCount, 0.0);
}

void TrajectoryProblem::set_parameters(const double* x) {
  int p = 0;
  for (int i = 0; i < m_ - 1; ++i) {
    q_xy_(0, i) = x[p++];
    q_xy_(1, i) = x[p++];
  }
  for (int i = 0; i < omega_ - 1; ++i) q_yaw_(0, i) = x[p++];
  ts_ = time_from_tau(x[p]);
  t_xy_.setConstant(ts_ / m_);
  t_yaw_.setConstant(ts_ / omega_);
  xy_.set_parameters(q_xy_, t_xy_);
  yaw_.set_parameters(q_yaw_, t_yaw_);
}

void TrajectoryProblem::yaw_location(int i, int j, int& k, double& frac) const {
  // Global time / yaw piece duration = (i + j / K) * Omega / M, exactly as a rational number.
  const long long num = static_cast<long long>(i * k_ + j) * omega_;
  const long long den = static_cast<long long>(m_) * k_;
  k = static_cast<int>(num / den);
  frac = static_cast<double>(num - static_cast<long long>(k) * den) / static_cast<double>(den);
  if (k >= omega_) {
    k = omega_ - 1;
    frac = 1.0;
  }
}

void TrajectoryProblem::forward(const SampleIn& in, SampleOut& out, SampleCache& c) const {
  const auto& lim = cfg_.limits;
  const bool flat = cfg_.backend.terrain_model == config::TerrainModel::kFlat;
  const mapping::GridSpec& gs = map_.spec();
  // Terrain at the pose, clamped into the map; leaving the map is its own constraint.
  const double eps = 1e-9;
  const double xc = std::clamp(in.x, gs.x_min + eps, gs.x_max() - eps);
  const double yc = std::clamp(in.y, gs.y_min + eps, gs.y_max() - eps);
  mapping::TerrainSample& ts = c.ts;
  const double ct = std::cos(in.th), st = std::sin(in.th);
  map_.sample(xc, yc, in.th, ct, st, ts);
  c.x_in = xc == in.x;
  c.y_in = yc == in.y;

  const double cpx = flat ? 1.0 : ts.cos_phi_x, cpy = flat ? 1.0 : ts.cos_phi_y;
  const double svx = flat ? 0.0 : ts.sin_vphi_x, svy = flat ? 0.0 : ts.sin_vphi_y;
  const double cxd = flat ? 1.0 : ts.cos_xi;  // in the dynamics
  const double cxt = ts.cos_xi;               // traversability is always the terrain's
  const double sp = std::sqrt(in.vx * in.vx + in.vy * in.vy + kSpeedEps);
  const double vxb = sp / cpx;
  const double at = in.ax * ct + in.ay * st, an = -in.ax * st + in.ay * ct;
  const double A = at / cpx + kGravity * svx, B = an / cpy + kGravity * svy;
  const double W = in.om / cxd;
  // Curvature |W| <= kappa_max v_x as (W^2 - kappa_max^2 v_x^2) / (kappa_max^2 (v_x^2 + delta)):
  // exact wherever v_x^2 >> delta, smooth at rest (where it forbids turning), and its tolerance is
  // not amplified at low speed as in kappa^2 = W^2 / (v_x^2 + delta).
  const double den = vxb * vxb + cfg_.backend.curvature_delta;
  const double vm2 = lim.v_max_mps * lim.v_max_mps, al2 = lim.a_lon_mps2 * lim.a_lon_mps2,
               at2 = lim.a_lat_mps2 * lim.a_lat_mps2, km2 = kappa_max_ * kappa_max_;
  // The non-holonomic residual in m/s, as the authors measure it (1e-3 m/s of side slip).
  out.h = in.vx * st - in.vy * ct;
  out.g[kSpeed] = vxb * vxb / vm2 - 1.0;
  out.g[kLonAcc] = A * A / al2 - 1.0;
  out.g[kLatAcc] = B * B / at2 - 1.0;
  out.g[kCurvature] = (W * W - km2 * vxb * vxb) / (km2 * den);
  out.g[kAttitude] = (lim.c_min - cxt) / lim.c_min;
  out.g[kRoughness] = ts.sigma / lim.sigma_max - 1.0;
  const double ox[4] = {gs.x_min - in.x, in.x - gs.x_max(), gs.y_min - in.y, in.y - gs.y_max()};
  const int ob = static_cast<int>(std::max_element(ox, ox + 4) - ox);
  out.g[kBounds] = ox[ob] / gs.xy_resolution;
  out.sigma = ts.sigma;
  c.out_axis = ob;
  c.cpx = cpx;
  c.cpy = cpy;
  c.svx = svx;
  c.svy = svy;
  c.cxd = cxd;
  c.ct = ct;
  c.st = st;
  c.sp = sp;
  c.vxb = vxb;
  c.at = at;
  c.an = an;
  c.A = A;
  c.B = B;
  c.W = W;
  c.den = den;
}

void TrajectoryProblem::backward(const SampleIn& in, const SampleOut& out, const SampleCache& c,
                                 double w_h, const double* w_g, double w_sigma,
                                 SampleGrad& gr) const {
  const auto& lim = cfg_.limits;
  const bool flat = cfg_.backend.terrain_model == config::TerrainModel::kFlat;
  const mapping::GridSpec& gs = map_.spec();
  const mapping::TerrainSample& ts = c.ts;
  const double cpx = c.cpx, cpy = c.cpy, cxd = c.cxd, ct = c.ct, st = c.st, sp = c.sp, vxb = c.vxb,
               at = c.at, an = c.an, A = c.A, B = c.B, W = c.W, den = c.den;
  const double vm2 = lim.v_max_mps * lim.v_max_mps, al2 = lim.a_lon_mps2 * lim.a_lon_mps2,
               at2 = lim.a_lat_mps2 * lim.a_lat_mps2, km2 = kappa_max_ * kappa_max_;
  // Reverse mode through the quantities of forward().
  // d g4 / d vxb with g4 = (W^2 - km2 v^2) / (km2 (v^2 + delta)).
  const double g4 = out.g[kCurvature];
  const double d_vxb =
      w_g[kSpeed] * 2.0 * vxb / vm2 + w_g[kCurvature] * (-2.0 * vxb / den - g4 * 2.0 * vxb / den);
  const double d_A = w_g[kLonAcc] * 2.0 * A / al2, d_B = w_g[kLatAcc] * 2.0 * B / at2;
  const double d_W = w_g[kCurvature] * 2.0 * W / den / km2;
  const double phi_prime =
      cfg_.backend.roughness_cost == config::RoughnessCost::kSigmaSquared ? 2.0 * ts.sigma : 1.0;
  const double d_sig = w_g[kRoughness] / lim.sigma_max + w_sigma * phi_prime;
  const double d_cxt = -w_g[kAttitude] / lim.c_min;
  const double d_at = d_A / cpx, d_an = d_B / cpy;
  const double d_cpx = -d_A * at / (cpx * cpx) - d_vxb * sp / (cpx * cpx);
  const double d_cpy = -d_B * an / (cpy * cpy);
  const double d_svx = d_A * kGravity, d_svy = d_B * kGravity;
  const double d_sp = d_vxb / cpx;
  const double d_cxd = -d_W * in.om / (cxd * cxd);
  gr.om = d_W / cxd;
  gr.vx = d_sp * in.vx / sp + w_h * st;
  gr.vy = d_sp * in.vy / sp - w_h * ct;
  gr.ax = d_at * ct - d_an * st;
  gr.ay = d_at * st + d_an * ct;
  gr.th = d_at * an - d_an * at + w_h * (in.vx * ct + in.vy * st);
  Eigen::Vector3d d_pose = d_cxt * ts.d_cos_xi + d_sig * ts.d_sigma;
  if (!flat)
    d_pose += d_cpx * ts.d_cos_phi_x + d_cpy * ts.d_cos_phi_y + d_svx * ts.d_sin_vphi_x +
              d_svy * ts.d_sin_vphi_y + d_cxd * ts.d_cos_xi;
  gr.x = c.x_in ? d_pose.x() : 0.0;
  gr.y = c.y_in ? d_pose.y() : 0.0;
  const int ob = c.out_axis;
  gr.th += d_pose.z();
  const double wb = w_g[kBounds] / gs.xy_resolution;
  if (ob == 0) gr.x -= wb;
  if (ob == 1) gr.x += wb;
  if (ob == 2) gr.y -= wb;
  if (ob == 3) gr.y += wb;
}

double TrajectoryProblem::evaluate(const double* x, double* grad, const Penalty* pen) {
  set_parameters(x);
  const auto& be = cfg_.backend;
  const double w_jerk = be.weight_jerk * f_scale_, w_rough = be.weight_roughness * f_scale_,
               w_time = be.weight_time * f_scale_;
  gd_c_xy_.setZero();
  gd_c_yaw_.setZero();
  gd_t_xy_.setZero();
  gd_t_yaw_.setZero();
  terms_.jerk =
      xy_.jerk_energy(w_jerk, gd_c_xy_, gd_t_xy_) + yaw_.jerk_energy(w_jerk, gd_c_yaw_, gd_t_yaw_);
  terms_.time = ts_;
  terms_.roughness = 0.0;
  double penalty = 0.0, gd_ts = 0.0;
  const double h_step = ts_ / m_ / k_;  // sample spacing [s]
  const double t_yaw = ts_ / omega_;
  const bool squared = be.roughness_cost == config::RoughnessCost::kSigmaSquared;
  const Eigen::MatrixXd& cxy = xy_.coeffs();
  const Eigen::MatrixXd& cyaw = yaw_.coeffs();
  SampleCache cache;  // forward() sets every field: one for all samples, not one each
  double res = 0.0;   // the PHR residual, as last_residual() states it
  for (int i = 0; i < m_; ++i) {
    for (int j = 0; j <= k_; ++j) {
      // A junction of two pieces is one point of the trajectory (MINCO makes it C^4 there) and
      // two samples, the last of piece i - 1 and the first of piece i, each with its own
      // multipliers. It is evaluated once, as piece i's first sample, where the total
      // derivative is the same (there the sample time depends on T_s not at all).
      if (j == k_ && i + 1 < m_) continue;
      const int s = i * (k_ + 1) + j;
      const int twins = j == 0 && i > 0 ? 2 : 1;  // samples s and s - 1 at a junction
      int yk;
      double frac;
      yaw_location(i, j, yk, frac);
      const SamplePoint sp(cxy, cyaw, i, j * h_step, yk, frac * t_yaw);
      const Basis& bx = sp.bx;
      const Basis& by = sp.by;
      const auto& p = sp.p;
      const auto& th = sp.th;
      const SampleIn in{p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], th[0], th[1]};
      SampleOut out;
      const double trap = j == 0 || j == k_ ? 0.5 * twins : 1.0;
      // Multiplier-weighted constraint gradient (PHR): w = rho c + multiplier, clipped for
      // inequalities, summed over the twins.
      double w_h = 0.0, w_g[kIneqCount] = {0, 0, 0, 0, 0, 0, 0};
      forward(in, out, cache);
      res = std::max(res, std::abs(out.h));
      const double phi = squared ? out.sigma * out.sigma : out.sigma;
      terms_.roughness += trap * h_step * phi;
      if (!pen)
        for (double g : out.g) res = std::max(res, std::max(g, 0.0));
      for (int twin = 0; twin < twins; ++twin) {
        const auto st = static_cast<std::size_t>(s - twin);
        h_[st] = out.h;
        for (int q = 0; q < kIneqCount; ++q) g_[st * kIneqCount + q] = out.g[q];
        if (!pen) continue;
        const double lam = pen->lambda[st];
        penalty += 0.5 * pen->rho * (out.h + lam / pen->rho) * (out.h + lam / pen->rho);
        w_h += pen->rho * out.h + lam;
        for (int q = 0; q < kIneqCount; ++q) {
          const double mu_rho = pen->mu[st * kIneqCount + q] / pen->rho;
          const double v = std::max(0.0, out.g[q] + mu_rho);
          penalty += 0.5 * pen->rho * v * v;
          w_g[q] += pen->rho * v;
          res = std::max(res, std::abs(std::max(out.g[q], -mu_rho)));
        }
      }
      if (!grad) continue;
      SampleGrad gr;
      backward(in, out, cache, w_h, w_g, w_rough * trap * h_step, gr);
      const double gpos[2] = {gr.x, gr.y}, gvel[2] = {gr.vx, gr.vy}, gacc[2] = {gr.ax, gr.ay};
      for (int k = 0; k < 6; ++k)
        for (int d = 0; d < 2; ++d)
          gd_c_xy_(6 * i + k, d) +=
              gpos[d] * bx.b[0][k] + gvel[d] * bx.b[1][k] + gacc[d] * bx.b[2][k];
      for (int k = 0; k < 6; ++k)
        gd_c_yaw_(6 * yk + k, 0) += gr.th * by.b[0][k] + gr.om * by.b[1][k];
      // Local times scale with T_s: t = j T_s / (M K) on x-y, frac T_s / Omega on yaw.
      const double dt_xy = static_cast<double>(j) / (m_ * k_), dt_yaw = frac / omega_;
      double dts = 0.0;
      for (int d = 0; d < 2; ++d) dts += gpos[d] * p[1][d] + gvel[d] * p[2][d] + gacc[d] * p[3][d];
      gd_ts += dts * dt_xy + (gr.th * th[1] + gr.om * th[2]) * dt_yaw;
      gd_ts += w_rough * trap * phi / (m_ * k_);  // the quadrature weight grows with T_s
    }
  }
  residual_ = res;
  const double f = w_jerk * terms_.jerk + w_rough * terms_.roughness + w_time * ts_;
  if (grad) {
    xy_.propagate(gd_c_xy_, gd_t_xy_, gd_q_xy_);
    yaw_.propagate(gd_c_yaw_, gd_t_yaw_, gd_q_yaw_);
    gd_ts += gd_t_xy_.sum() / m_ + gd_t_yaw_.sum() / omega_ + w_time;
    int p = 0;
    for (int i = 0; i < m_ - 1; ++i) {
      grad[p++] = gd_q_xy_(0, i);
      grad[p++] = gd_q_xy_(1, i);
    }
    for (int i = 0; i < omega_ - 1; ++i) grad[p++] = gd_q_yaw_(0, i);
    grad[p] = gd_ts * dtime_dtau(x[p]);
  }
  return f + penalty;
}

double TrajectoryProblem::cost() const {
  const auto& be = cfg_.backend;
  return be.weight_jerk * terms_.jerk + be.weight_roughness * terms_.roughness +
         be.weight_time * terms_.time;
}

void TrajectoryProblem::set_scale_from(const double* x) {
  f_scale_ = 1.0;
  std::vector<double> g(static_cast<std::size_t>(dim_));
  evaluate(x, g.data(), nullptr);
  double norm = 0.0;
  for (double v : g) norm = std::max(norm, std::abs(v));
  f_scale_ = 1.0 / std::max(1.0, norm);
}

Trajectory TrajectoryProblem::trajectory(const double* x) {
  set_parameters(x);
  Trajectory t;
  t.xy.durations = xy_.durations();
  t.xy.coeffs = xy_.coeffs();
  t.yaw.durations = yaw_.durations();
  t.yaw.coeffs = yaw_.coeffs();
  return t;
}

void TrajectoryProblem::aggregate_constraints(const double* x, double rho,
                                              std::vector<double>& values,
                                              std::vector<double>& jac) {
  set_parameters(x);
  constexpr int kRows = kAggregateRows;
  const int n = dim_, nxy = 2 * (m_ - 1), ns = k_ + 1;
  values.assign(static_cast<std::size_t>(m_) * kRows, 0.0);
  jac.assign(static_cast<std::size_t>(m_) * kRows * n, 0.0);
  // Forward sensitivities d(coefficients)/dx: one banded solve per waypoint and one for T_s.
  xy_.waypoint_sensitivities(s_xy_);
  yaw_.waypoint_sensitivities(s_yaw_);
  const double dts = dtime_dtau(x[n - 1]);
  const Eigen::MatrixXd st_xy = xy_.uniform_time_sensitivity() * dts;
  const Eigen::MatrixXd st_yaw = yaw_.uniform_time_sensitivity() * dts;
  const double h_step = ts_ / m_ / k_, t_yaw = ts_ / omega_;
  const Eigen::MatrixXd& cxy = xy_.coeffs();
  const Eigen::MatrixXd& cyaw = yaw_.coeffs();
  std::vector<SamplePoint> pts;
  pts.reserve(static_cast<std::size_t>(ns));
  std::vector<int> yks(static_cast<std::size_t>(ns));
  std::vector<double> fracs(static_cast<std::size_t>(ns)), weight(static_cast<std::size_t>(ns));
  std::vector<std::array<double, kRows>> val(static_cast<std::size_t>(ns));
  std::vector<std::array<SampleGrad, kRows>> local(static_cast<std::size_t>(ns));
  double unit[kIneqCount];
  // Per piece: each row's gradient with respect to the piece's x-y coefficients (per axis), its
  // yaw pieces' coefficients, and the samples' explicit dependence on T_s.
  Eigen::Matrix<double, kRows, 6> gx, gy;
  Eigen::MatrixXd gyaw;
  Eigen::Matrix<double, kRows, 1> g_ts;
  for (int i = 0; i < m_; ++i) {
    pts.clear();
    for (int j = 0; j < ns; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      yaw_location(i, j, yks[ju], fracs[ju]);
      pts.emplace_back(cxy, cyaw, i, j * h_step, yks[ju], fracs[ju] * t_yaw);
      const auto& p = pts.back().p;
      const auto& th = pts.back().th;
      const SampleIn in{p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], th[0], th[1]};
      SampleOut out;
      SampleCache cache;
      forward(in, out, cache);
      const auto s = static_cast<std::size_t>(i * ns + j);
      h_[s] = out.h;
      for (int q = 0; q < kIneqCount; ++q) {
        g_[s * kIneqCount + static_cast<std::size_t>(q)] = out.g[q];
        val[ju][static_cast<std::size_t>(q)] = out.g[q];
        for (double& u : unit) u = 0.0;
        unit[q] = 1.0;
        backward(in, out, cache, 0.0, unit, 0.0, local[ju][static_cast<std::size_t>(q)]);
      }
      for (double& u : unit) u = 0.0;
      backward(in, out, cache, 1.0, unit, 0.0, local[ju][kIneqCount]);
      val[ju][kIneqCount] = out.h;
    }
    const int yk_lo = *std::min_element(yks.begin(), yks.end());
    const int yk_span = *std::max_element(yks.begin(), yks.end()) - yk_lo + 1;
    gx.setZero();
    gy.setZero();
    gyaw.setZero(kRows, 6 * yk_span);
    g_ts.setZero();
    for (int r = 0; r < kRows; ++r) {
      const auto ru = static_cast<std::size_t>(r);
      // Each row is a weighted sum of its samples' gradients: the softmax weights of the smooth
      // maximum, or h_s / ||h|| for the norm (weight[j] / sum below).
      double sum = 0.0;
      double& value = values[static_cast<std::size_t>(i * kRows + r)];
      if (r < kIneqCount) {
        double vmax = -HUGE_VAL;
        for (int j = 0; j < ns; ++j) vmax = std::max(vmax, val[static_cast<std::size_t>(j)][ru]);
        for (int j = 0; j < ns; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          weight[ju] = std::exp(rho * (val[ju][ru] - vmax));
          sum += weight[ju];
        }
        value = vmax + std::log(sum) / rho;
      } else {
        double squares = 0.0;
        for (int j = 0; j < ns; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          weight[ju] = val[ju][ru];
          squares += weight[ju] * weight[ju];
        }
        value = std::sqrt(squares);
        sum = std::max(value, 1e-300);  // the norm's gradient at h = 0 is taken as 0
      }
      for (int j = 0; j < ns; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        const double w = weight[ju] / sum;
        const SampleGrad& lg = local[ju][ru];
        const SamplePoint& sp = pts[ju];
        const int yc = 6 * (yks[ju] - yk_lo);
        for (int k = 0; k < 6; ++k) {
          gx(r, k) += w * (lg.x * sp.bx.b[0][k] + lg.vx * sp.bx.b[1][k] + lg.ax * sp.bx.b[2][k]);
          gy(r, k) += w * (lg.y * sp.bx.b[0][k] + lg.vy * sp.bx.b[1][k] + lg.ay * sp.bx.b[2][k]);
          gyaw(r, yc + k) += w * (lg.th * sp.by.b[0][k] + lg.om * sp.by.b[1][k]);
        }
        const auto& p = sp.p;
        const double d_xy = lg.x * p[1][0] + lg.y * p[1][1] + lg.vx * p[2][0] + lg.vy * p[2][1] +
                            lg.ax * p[3][0] + lg.ay * p[3][1];
        g_ts(r) +=
            w * (d_xy * j / (m_ * k_) + (lg.th * sp.th[1] + lg.om * sp.th[2]) * fracs[ju] / omega_);
      }
    }
    // Chained to x: small dense products with the piece's rows of the sensitivities.
    const Eigen::Matrix<double, kRows, Eigen::Dynamic> jx = gx * s_xy_.middleRows(6 * i, 6);
    const Eigen::Matrix<double, kRows, Eigen::Dynamic> jy = gy * s_xy_.middleRows(6 * i, 6);
    const Eigen::Matrix<double, kRows, Eigen::Dynamic> jyaw =
        gyaw * s_yaw_.middleRows(6 * yk_lo, 6 * yk_span);
    const Eigen::Matrix<double, kRows, 1> jts = g_ts * dts + gx * st_xy.block(6 * i, 0, 6, 1) +
                                                gy * st_xy.block(6 * i, 1, 6, 1) +
                                                gyaw * st_yaw.middleRows(6 * yk_lo, 6 * yk_span);
    for (int r = 0; r < kRows; ++r) {
      double* row = &jac[static_cast<std::size_t>(i * kRows + r) * static_cast<std::size_t>(n)];
      for (int w = 0; w < m_ - 1; ++w) {
        row[2 * w] = jx(r, w);
        row[2 * w + 1] = jy(r, w);
      }
      for (int w = 0; w < omega_ - 1; ++w) row[nxy + w] = jyaw(r, w);
      row[n - 1] = jts(r);
    }
  }
}

}  // namespace uneven::backend
