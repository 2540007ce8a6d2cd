#include "uneven/tracking/mpc.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <vector>

#include "uneven/core/types.hpp"
#include "uneven/tracking/dense_qp.hpp"
#include "uneven/tracking/mpc_qp.hpp"

namespace uneven::tracking {

/// Preallocated QP data: min dU' H dU + 2 g' dU subject to lo <= dU <= hi and
/// |D dU + d| <= delta_max, where dU stacks the N input deviations (v, steer).
struct MpcController::Qp {
  int n = 0, horizon = 0;
  std::vector<PredictionStep> steps;            // the error dynamics along the reference
  Eigen::MatrixXd h;                            // 2N x 2N
  Eigen::VectorXd g, du, lo, hi, d, delta_max;  // d: input changes of the feed-forward
  MpcWeights weights;
  Eigen::LLT<Eigen::MatrixXd> llt, kkt_llt;
  // ADMM (the OSQP iteration) on l <= A z <= u with A = [I; D]: box rows, then change rows.
  Eigen::MatrixXd kkt;
  Eigen::VectorXd az, zc, y, rhs, xt, lo_all, hi_all;
  bool warm = false;

  Eigen::VectorXd apply_a(const Eigen::VectorXd& z) const {
    Eigen::VectorXd out(2 * n);
    out.head(n) = z;
    for (int i = 0; i < n; ++i) out[n + i] = z[i] - (i >= 2 ? z[i - 2] : 0.0);
    return out;
  }
  Eigen::VectorXd apply_at(const Eigen::VectorXd& w) const {
    Eigen::VectorXd out = w.head(n);
    for (int i = 0; i < n; ++i) out[i] += w[n + i] - (i + 2 < n ? w[n + i + 2] : 0.0);
    return out;
  }
  /// Returns iterations used; `du` holds the solution, clipped to the box rows.
  int admm(int max_iterations) {
    // rho 1 measured best of 0.1 .. 30 (125 iterations per QP on desert; 0.3: 198, 3: 178).
    constexpr double kRho = 1.0, kSigma = 1e-6, kAlpha = 1.6, kEps = 1e-5;
    for (int i = 0; i < n; ++i) {
      lo_all[i] = lo[i];
      hi_all[i] = hi[i];
      lo_all[n + i] = -delta_max[i] - d[i];
      hi_all[n + i] = delta_max[i] - d[i];
    }
    // M = H + sigma I + rho A'A, A'A = I + D'D.
    kkt = h;
    for (int i = 0; i < n; ++i) {
      kkt(i, i) += kSigma + kRho * (1.0 + 1.0 + (i + 2 < n ? 1.0 : 0.0));
      if (i + 2 < n) {
        kkt(i, i + 2) -= kRho;
        kkt(i + 2, i) -= kRho;
      }
    }
    kkt_llt.compute(kkt);
    if (!warm) {
      xt = du.cwiseMax(lo).cwiseMin(hi);
      zc = apply_a(xt).cwiseMax(lo_all).cwiseMin(hi_all);
      y.setZero(2 * n);
    } else {
      xt = du;  // previous solution: one control period older, a close start
      zc = apply_a(xt).cwiseMax(lo_all).cwiseMin(hi_all);
    }
    int it = 0;
    for (; it < max_iterations; ++it) {
      rhs = kSigma * xt - g + apply_at(kRho * zc - y);
      const Eigen::VectorXd x_tilde = kkt_llt.solve(rhs);
      const Eigen::VectorXd z_tilde = apply_a(x_tilde);
      xt = kAlpha * x_tilde + (1.0 - kAlpha) * xt;
      const Eigen::VectorXd z_relaxed = kAlpha * z_tilde + (1.0 - kAlpha) * zc;
      const Eigen::VectorXd z_new = (z_relaxed + y / kRho).cwiseMax(lo_all).cwiseMin(hi_all);
      y += kRho * (z_relaxed - z_new);
      zc = z_new;
      if (it % 5 == 4) {
        const double primal = (apply_a(xt) - zc).lpNorm<Eigen::Infinity>();
        const double dual = (h * xt + g + apply_at(y)).lpNorm<Eigen::Infinity>();
        if (primal < kEps && dual < kEps * std::max(1.0, g.lpNorm<Eigen::Infinity>())) {
          ++it;
          break;
        }
      }
    }
    du = xt.cwiseMax(lo).cwiseMin(hi);
    warm = true;
    return it;
  }
  // The same QP for the dual active-set method: box rows, then change rows.
  std::vector<SparseRow> rows;
  DenseQp dual_active_set;
  void fill_rows() {
    rows.resize(static_cast<std::size_t>(2 * n));
    for (int i = 0; i < n; ++i) {
      SparseRow& box = rows[static_cast<std::size_t>(i)];
      box.i0 = i;
      box.lower = lo[i];
      box.upper = hi[i];
      SparseRow& change = rows[static_cast<std::size_t>(n + i)];
      change.i0 = i;
      change.i1 = i >= 2 ? i - 2 : -1;
      change.c1 = -1.0;
      change.lower = -delta_max[i] - d[i];
      change.upper = delta_max[i] - d[i];
    }
  }
  std::vector<double> x, lb, ub, tol;
  std::unique_ptr<nlopt::opt> slsqp;
  std::vector<ReferenceState> refs;

  double objective(const double* z, double* grad) const {
    Eigen::Map<const Eigen::VectorXd> zv(z, n);
    const Eigen::VectorXd hz = h * zv;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * (hz + g);
    return zv.dot(hz) + 2.0 * g.dot(zv);
  }
  // Rows 2 i, 2 i + 1 (channel j of step k, i = 2 k + j): +(change) - max, -(change) - max.
  void changes(unsigned m, double* result, const double* z, double* grad) const {
    if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
    for (int i = 0; i < n; ++i) {
      const double change = z[i] - (i >= 2 ? z[i - 2] : 0.0) + d[i];
      result[2 * i] = change - delta_max[i];
      result[2 * i + 1] = -change - delta_max[i];
      if (grad) {
        double* r0 = grad + static_cast<std::size_t>(2 * i) * n;
        double* r1 = r0 + n;
        r0[i] = 1.0;
        r1[i] = -1.0;
        if (i >= 2) {
          r0[i - 2] = -1.0;
          r1[i - 2] = 1.0;
        }
      }
    }
  }
  bool feasible(const Eigen::VectorXd& z) const {
    for (int i = 0; i < n; ++i) {
      if (z[i] < lo[i] - 1e-9 || z[i] > hi[i] + 1e-9) return false;
      const double change = z[i] - (i >= 2 ? z[i - 2] : 0.0) + d[i];
      if (std::abs(change) > delta_max[i] + 1e-9) return false;
    }
    return true;
  }
};

MpcController::MpcController(const config::TrackingOptions& config)
    : qp_(std::make_unique<Qp>()),
      cfg_(config.tracking),
      wheelbase_(config.vehicle.wheelbase_m),
      max_steer_(config.vehicle.max_steer_rad) {
  Qp& q = *qp_;
  const int N = cfg_.mpc_horizon;
  q.horizon = N;
  q.n = 2 * N;
  q.steps.resize(static_cast<std::size_t>(N));
  q.h.setZero(2 * N, 2 * N);
  q.g.setZero(2 * N);
  q.du.setZero(2 * N);
  q.lo.setZero(2 * N);
  q.hi.setZero(2 * N);
  q.d.setZero(2 * N);
  q.delta_max.setZero(2 * N);
  for (int k = 0; k < N; ++k) {
    q.delta_max[2 * k] = cfg_.mpc_dv_max_mps;
    q.delta_max[2 * k + 1] = cfg_.mpc_dsteer_max_rad;
  }
  q.weights.q << cfg_.mpc_q[0], cfg_.mpc_q[1], cfg_.mpc_q[2];
  q.weights.r << cfg_.mpc_r[0], cfg_.mpc_r[1];
  q.weights.rd << cfg_.mpc_rd[0], cfg_.mpc_rd[1];
  q.lo_all.setZero(4 * N);
  q.hi_all.setZero(4 * N);
  q.y.setZero(4 * N);
  q.x.resize(static_cast<std::size_t>(q.n));
  q.lb.resize(q.x.size());
  q.ub.resize(q.x.size());
  q.tol.assign(2 * q.x.size(), 1e-9);
  q.refs.resize(static_cast<std::size_t>(N) + 1);
  q.slsqp = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, static_cast<unsigned>(q.n));
  q.slsqp->set_min_objective(
      [](unsigned, const double* z, double* grad, void* data) {
        return static_cast<const Qp*>(data)->objective(z, grad);
      },
      &q);
  q.slsqp->add_inequality_mconstraint(
      [](unsigned m, double* result, unsigned, const double* z, double* grad, void* data) {
        static_cast<const Qp*>(data)->changes(m, result, z, grad);
      },
      &q, q.tol);
  q.slsqp->set_xtol_rel(1e-8);
  q.slsqp->set_ftol_rel(1e-12);
  q.slsqp->set_maxeval(cfg_.mpc_max_evaluations);
}

MpcController::~MpcController() = default;

MpcCommand MpcController::solve(double x, double y, double yaw, double t, const Reference& ref,
                                double prev_v, double prev_steer) {
  const auto t0 = std::chrono::steady_clock::now();
  Qp& q = *qp_;
  const int N = q.horizon;
  const double dt = cfg_.mpc_dt_s, L = wheelbase_;
  for (int k = 0; k <= N; ++k) q.refs[static_cast<std::size_t>(k)] = ref.at(t + k * dt);

  // Error dynamics linearised along the reference: e_{k+1} = A_k e_k + B_k du_k + c_k, where
  // c_k is the reference's own one-step discretisation residual.
  const Eigen::Vector3d e0(x - q.refs[0].x, y - q.refs[0].y, wrap_angle(yaw - q.refs[0].yaw));
  Eigen::Vector3d e = e0;
  for (int k = 0; k < N; ++k) {
    const ReferenceState& r = q.refs[static_cast<std::size_t>(k)];
    const ReferenceState& r1 = q.refs[static_cast<std::size_t>(k) + 1];
    const double c = std::cos(r.yaw), s = std::sin(r.yaw), tn = std::tan(r.steer);
    PredictionStep& step = q.steps[static_cast<std::size_t>(k)];
    step.a02 = -r.v * s * dt;
    step.a12 = r.v * c * dt;
    step.b << c * dt, 0.0, s * dt, 0.0, tn / L * dt,
        r.v / (L * std::cos(r.steer) * std::cos(r.steer)) * dt;
    step.c << r.x + r.v * c * dt - r1.x, r.y + r.v * s * dt - r1.y,
        r.yaw + r.v * tn / L * dt - r1.yaw;
    e = step.a() * e + step.c;
    step.free = e;
  }
  // Input changes of the feed-forward itself and the bounds on the deviations.
  for (int k = 0; k < N; ++k) {
    const ReferenceState& r = q.refs[static_cast<std::size_t>(k)];
    const double pv = k == 0 ? prev_v : q.refs[static_cast<std::size_t>(k) - 1].v;
    const double ps = k == 0 ? prev_steer : q.refs[static_cast<std::size_t>(k) - 1].steer;
    q.d[2 * k] = r.v - pv;
    q.d[2 * k + 1] = r.steer - ps;
    q.lo[2 * k] = -cfg_.mpc_v_max_mps - r.v;
    q.hi[2 * k] = cfg_.mpc_v_max_mps - r.v;
    q.lo[2 * k + 1] = -max_steer_ - r.steer;
    q.hi[2 * k + 1] = max_steer_ - r.steer;
  }
  // Most periods: the unconstrained minimiser satisfies every bound. Otherwise the condensed
  // QP for the constrained solver.
  riccati_minimiser(q.steps, e0, q.weights, q.d, q.du);
  const bool constrained = !q.feasible(q.du);
  if (constrained) {
    condense_qp(q.steps, q.weights, q.d, q.h, q.g);
    q.llt.compute(q.h);
    q.du = q.llt.solve(-q.g);
  }
  ++stats_.solves;
  if (constrained && cfg_.mpc_solver == config::MpcSolver::kActiveSet) {
    ++stats_.constrained;
    q.fill_rows();
    const DenseQpResult res =
        q.dual_active_set.solve(q.llt, q.g, q.rows, q.du, cfg_.mpc_max_iterations);
    stats_.iterations += res.iterations;
    if (!res.solved) {
      ++stats_.failures;  // the last iterate, clipped; the robot's limits clamp the rest
      q.du = q.du.cwiseMax(q.lo).cwiseMin(q.hi);
    }
  } else if (constrained && cfg_.mpc_solver == config::MpcSolver::kAdmm) {
    ++stats_.constrained;
    if (q.warm) q.du = q.xt;
    const int used = q.admm(cfg_.mpc_max_iterations);
    stats_.iterations += used;
    if (used >= cfg_.mpc_max_iterations) ++stats_.failures;
  } else if (constrained) {
    ++stats_.constrained;
    for (int i = 0; i < q.n; ++i) {
      q.lb[static_cast<std::size_t>(i)] = q.lo[i];
      q.ub[static_cast<std::size_t>(i)] = q.hi[i];
      q.x[static_cast<std::size_t>(i)] = std::clamp(q.du[i], q.lo[i], q.hi[i]);
    }
    try {
      q.slsqp->set_lower_bounds(q.lb);
      q.slsqp->set_upper_bounds(q.ub);
      double f = 0.0;
      q.slsqp->optimize(q.x, f);
      q.du = Eigen::Map<const Eigen::VectorXd>(q.x.data(), q.n);
    } catch (const std::exception&) {
      ++stats_.failures;  // keep the clipped minimiser; the robot's limits clamp the rest
      q.du = Eigen::Map<const Eigen::VectorXd>(q.x.data(), q.n);
    }
  }
  MpcCommand cmd;
  cmd.v = std::clamp(q.refs[0].v + q.du[0], -cfg_.mpc_v_max_mps, cfg_.mpc_v_max_mps);
  cmd.steer = std::clamp(q.refs[0].steer + q.du[1], -max_steer_, max_steer_);
  // Feed-forward acceleration of the reference (the plan's own later inputs are re-planned).
  cmd.accel = (q.refs[1].v - q.refs[0].v) / dt;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  stats_.total_ms += ms;
  stats_.max_ms = std::max(stats_.max_ms, ms);
  return cmd;
}

}  // namespace uneven::tracking
