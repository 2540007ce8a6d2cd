#include "uneven/backend/penalty_minco.hpp"

#include <cmath>
#include <nlopt.hpp>

#include "problem.hpp"
#include "uneven/backend/minco.hpp"
#include "uneven/core/clock.hpp"

namespace uneven::backend {

// The same map as the proposed back end's duration variable (problem.hpp).
double exp_c2(double tau) { return time_from_tau(tau); }
double exp_c2_derivative(double tau) { return dtime_dtau(tau); }
double log_c2(double t) { return tau_from_time(t); }

class PenaltyMinco::Impl {
 public:
  Minco minco;
  Eigen::MatrixXd inner, gd_c, gd_inner;
  Eigen::VectorXd durations, gd_t;
};

PenaltyMinco::PenaltyMinco(const mapping::SurfaceGrid& surface, const PenaltyMincoOptions& options,
                           const Eigen::Matrix3d& head, const Eigen::Matrix3d& tail, int pieces)
    : surface_(surface), options_(options), pieces_(pieces), impl_(std::make_shared<Impl>()) {
  impl_->minco.set_conditions(head, tail, pieces);
  impl_->inner.resize(3, pieces - 1);
  impl_->durations.resize(pieces);
}

PiecewiseQuintic PenaltyMinco::trajectory(const double* x) {
  Impl& m = *impl_;
  for (int i = 0; i + 1 < pieces_; ++i)
    for (int d = 0; d < 3; ++d) m.inner(d, i) = x[3 * i + d];
  m.durations.setConstant(exp_c2(x[3 * (pieces_ - 1)]));
  m.minco.set_parameters(m.inner, m.durations);
  PiecewiseQuintic q;
  q.durations = m.durations;
  q.coeffs = m.minco.coeffs();
  return q;
}

double PenaltyMinco::cost(const double* x, double* grad) {
  Impl& m = *impl_;
  const double tau = x[3 * (pieces_ - 1)];
  const double t_piece = exp_c2(tau);
  for (int i = 0; i + 1 < pieces_; ++i)
    for (int d = 0; d < 3; ++d) m.inner(d, i) = x[3 * i + d];
  m.durations.setConstant(t_piece);
  m.minco.set_parameters(m.inner, m.durations);
  m.gd_c.setZero(6 * pieces_, 3);
  m.gd_t.setZero(pieces_);
  double cost = m.minco.jerk_energy(1.0, m.gd_c, m.gd_t);
  cost += options_.rho_time * pieces_ * t_piece;

  const PenaltyMincoOptions& o = options_;
  const int k = o.samples_per_piece;
  const double step = t_piece / k;
  const double a_log = 2.0 * o.clearance_m / std::log(401.0);
  const double v2max = o.v_max * o.v_max, a2max = o.a_max * o.a_max;
  const Eigen::MatrixXd& c = m.minco.coeffs();
  double penalty = 0.0;
  for (int i = 0; i < pieces_; ++i) {
    const auto ci = c.block<6, 3>(6 * i, 0);
    for (int j = 0; j <= k; ++j) {
      const double s = static_cast<double>(j) / k;
      const double t = s * t_piece, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
      Eigen::Matrix<double, 6, 1> b0, b1, b2, b3;
      b0 << 1, t, t2, t3, t4, t5;
      b1 << 0, 1, 2 * t, 3 * t2, 4 * t3, 5 * t4;
      b2 << 0, 0, 2, 6 * t, 12 * t2, 20 * t3;
      b3 << 0, 0, 0, 6, 24 * t, 60 * t2;
      const Eigen::Vector3d p = ci.transpose() * b0, v = ci.transpose() * b1,
                            a = ci.transpose() * b2, jk = ci.transpose() * b3;
      double pen = 0.0;
      Eigen::Vector3d gp = Eigen::Vector3d::Zero(), gv = Eigen::Vector3d::Zero(),
                      ga = Eigen::Vector3d::Zero();
      Eigen::Vector2d g2;
      const double d = surface_.distance_at(p.x(), p.y(), &g2);
      if (d < o.clearance_m) {
        const double e = o.clearance_m - d;
        pen += o.rho_obstacle * e * e * e;
        gp.head<2>() -= 3.0 * o.rho_obstacle * e * e * g2;
      }
      const double f = surface_.field_at(p.x(), p.y(), &g2);
      const double tc = a_log * std::log1p(f);
      if (tc > 0.0) {
        pen += 0.3 * o.rho_obstacle * tc * tc * tc;
        gp.head<2>() += 0.9 * o.rho_obstacle * tc * tc * a_log / (1.0 + f) * g2;
      }
      const double vp = v.squaredNorm() - v2max;
      if (vp > 0.0) {
        pen += o.rho_velocity * vp * vp * vp;
        gv += 6.0 * o.rho_velocity * vp * vp * v;
      }
      const double ap = a.squaredNorm() - a2max;
      if (ap > 0.0) {
        pen += o.rho_acceleration * ap * ap * ap;
        ga += 6.0 * o.rho_acceleration * ap * ap * a;
      }
      if (pen == 0.0) continue;
      const double w = (j == 0 || j == k) ? 0.5 : 1.0;
      penalty += w * step * pen;
      m.gd_c.block<6, 3>(6 * i, 0) +=
          w * step * (b0 * gp.transpose() + b1 * gv.transpose() + b2 * ga.transpose());
      // The sample's time is s T: its derivative moves the sample along the trajectory; the
      // quadrature weight T / K grows with T.
      m.gd_t(i) += w * pen / k + w * step * s * (gp.dot(v) + gv.dot(a) + ga.dot(jk));
    }
  }
  cost += penalty;
  last_penalty_ = penalty;
  if (grad) {
    m.minco.propagate(m.gd_c, m.gd_t, m.gd_inner);
    for (int i = 0; i + 1 < pieces_; ++i)
      for (int d = 0; d < 3; ++d) grad[3 * i + d] = m.gd_inner(d, i);
    grad[3 * (pieces_ - 1)] = (m.gd_t.sum() + o.rho_time * pieces_) * exp_c2_derivative(tau);
  }
  return cost;
}

namespace {

struct SolveContext {
  PenaltyMinco* problem;
  int evaluations = 0;
  CpuBudget budget;
  nlopt::opt* opt = nullptr;
  double scale = 1.0;  // objective factor: NLopt's first step is about |scale g| long
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<SolveContext*>(data);
  ++ctx->evaluations;
  if (ctx->budget.exhausted()) ctx->opt->force_stop();
  const double f = ctx->problem->cost(x, grad);
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] *= ctx->scale;
  // A trial step far out (durations near 0: jerk ~ 1 / T^5) overflows; a huge finite value
  // lets the line search step back instead of failing.
  return std::isfinite(f) ? ctx->scale * f : 1e300;
}

}  // namespace

PenaltyMincoResult optimize_penalty_minco(const mapping::SurfaceGrid& surface,
                                          const PenaltyMincoOptions& options,
                                          const std::vector<Eigen::Vector3d>& points,
                                          const Eigen::Vector3d& start_velocity,
                                          const Eigen::Vector3d& goal_velocity,
                                          double piece_time_s) {
  PenaltyMincoResult r;
  const int pieces = static_cast<int>(points.size()) - 1;
  if (pieces < 1 || !(piece_time_s > 0.0)) {
    r.message = "penalty MINCO: needs two waypoints and a positive duration";
    return r;
  }
  Eigen::Matrix3d head, tail;
  head << points.front().transpose(), start_velocity.transpose(), Eigen::RowVector3d::Zero();
  tail << points.back().transpose(), goal_velocity.transpose(), Eigen::RowVector3d::Zero();
  PenaltyMinco problem(surface, options, head, tail, pieces);
  std::vector<double> x(static_cast<std::size_t>(problem.variables()));
  for (int i = 1; i < pieces; ++i)
    for (int d = 0; d < 3; ++d) x[static_cast<std::size_t>(3 * (i - 1) + d)] = points[i](d);
  x.back() = log_c2(piece_time_s);
  r.cost_initial = problem.cost(x.data(), nullptr);

  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
  SolveContext ctx{&problem, 0, CpuBudget(options.time_limit_s), &opt};
  {
    // The first L-BFGS step is as long as the gradient: scale the objective so that it moves
    // the variables by about a centimetre-sized fraction of a waypoint spacing, not metres.
    std::vector<double> g(x.size());
    problem.cost(x.data(), g.data());
    double norm = 0.0;
    for (double v : g) norm += v * v;
    norm = std::sqrt(norm);
    if (norm > 0.0 && std::isfinite(norm)) ctx.scale = 0.1 / norm;
  }
  opt.set_min_objective(objective, &ctx);
  opt.set_maxeval(options.max_evaluations);
  opt.set_ftol_rel(options.ftol_rel);
  double f = 0.0;
  try {
    const nlopt::result res = opt.optimize(x, f);
    r.solver_result = nlopt_result_to_string(static_cast<nlopt_result>(res));
  } catch (const nlopt::roundoff_limited&) {
    r.solver_result = nlopt_result_to_string(NLOPT_ROUNDOFF_LIMITED);
  } catch (const nlopt::forced_stop&) {
    r.solver_result = nlopt_result_to_string(NLOPT_FORCED_STOP);
  } catch (const std::runtime_error&) {
    // L-BFGS's line search gave up: x holds the best point found, which is what a pure
    // penalty method returns.
    r.solver_result = nlopt_result_to_string(NLOPT_FAILURE);
  }
  r.evaluations = ctx.evaluations;
  r.cost_final = problem.cost(x.data(), nullptr);
  r.trajectory = problem.trajectory(x.data());
  if (!std::isfinite(r.cost_final) || !r.trajectory.coeffs.allFinite()) {
    r.message = "penalty MINCO: the optimiser returned a non-finite trajectory";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace uneven::backend
