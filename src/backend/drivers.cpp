// The two augmented-Lagrangian drivers around NLopt (NLopt stays in this file).
#include "drivers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlopt.hpp>

#include "uneven/core/log.hpp"

namespace uneven::backend {
namespace {

// Reading a thread's CPU clock is a system call (no vDSO path), 3 % of the back end's time when
// made after every evaluation; every 8th overshoots a budget by under half a millisecond.
constexpr int kBudgetStride = 8;

bool all_finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// The residual per constraint type at the last evaluate, for the debug log.
std::string describe_residuals(const TrajectoryProblem& problem, const Penalty* pen) {
  double hmax = 0.0, gmax[kIneqCount] = {0, 0, 0, 0, 0, 0, 0};
  for (double h : problem.equality_values()) hmax = std::max(hmax, std::abs(h));
  const auto& gv = problem.inequality_values();
  for (std::size_t i = 0; i < gv.size(); ++i)
    gmax[i % kIneqCount] =
        std::max(gmax[i % kIneqCount], std::max(gv[i], pen ? -pen->mu[i] / pen->rho : 0.0));
  char line[224];
  std::snprintf(line, sizeof line,
                ", residual %.3g (h %.2g; g speed %.2g lon %.2g lat %.2g curv %.2g att %.2g rough "
                "%.2g map %.2g), T %.3f s",
                problem.last_residual(), hmax, gmax[0], gmax[1], gmax[2], gmax[3], gmax[4], gmax[5],
                gmax[6], problem.cost_terms().time);
  return line;
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& ctx = *static_cast<Context*>(data);
  ++ctx.evaluations;
  // AUGLAG evaluates the objective without gradient only at the start and after each of its
  // outer iterations (its subproblems ask for the gradient).
  if (!grad) ++ctx.value_only_evaluations;
  try {
    const double f = ctx.problem->evaluate(x, grad, ctx.penalty);
    if (!std::isfinite(f) || (grad && !all_finite(grad, n))) {
      ctx.error = "non-finite objective or gradient";
      ctx.opt->force_stop();
      return HUGE_VAL;
    }
    if (ctx.objective_factor != 1.0 && grad)
      for (unsigned i = 0; i < n; ++i) grad[i] *= ctx.objective_factor;
    const bool test_here = ctx.early_tolerance > 0.0 &&
                           (!ctx.early_at_outer_ends || (!grad && ctx.value_only_evaluations > 1));
    if (test_here && ctx.problem->last_residual() < ctx.early_tolerance) {
      ctx.early = true;
      ctx.early_x.assign(x, x + n);
      ctx.opt->force_stop();
    } else if (ctx.budget && ctx.evaluations % kBudgetStride == 0 && ctx.budget->exhausted()) {
      ctx.out_of_time = true;
      ctx.opt->force_stop();
    }
    return f * ctx.objective_factor;
  } catch (const std::exception& e) {
    ctx.error = e.what();
    ctx.opt->force_stop();
    return HUGE_VAL;
  }
}

/// AUGLAG's constraints: the per-piece aggregates of TrajectoryProblem::aggregate_constraints
/// (NLopt evaluates the objective and the constraints in separate callbacks; the values at the
/// last x are kept for a call without gradient at the same point).
void aggregated_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                            void* data) {
  auto& ctx = *static_cast<Context*>(data);
  try {
    const bool same = ctx.last_x.size() == n &&
                      std::memcmp(ctx.last_x.data(), x, n * sizeof(double)) == 0 &&
                      ctx.jac.size() == static_cast<std::size_t>(m) * n;
    if (!same) {
      ctx.problem->aggregate_constraints(x, ctx.aggregate_rho, ctx.values, ctx.jac);
      ctx.last_x.assign(x, x + n);
    }
    if (ctx.values.size() != m) throw std::logic_error("constraint count mismatch");
    if (!all_finite(ctx.values.data(), m) || (grad && !all_finite(ctx.jac.data(), ctx.jac.size())))
      throw std::runtime_error("non-finite constraint or constraint gradient");
    for (unsigned i = 0; i < m; ++i) result[i] = ctx.constraint_scale * ctx.values[i];
    if (grad)
      for (std::size_t i = 0; i < ctx.jac.size(); ++i) grad[i] = ctx.constraint_scale * ctx.jac[i];
  } catch (const std::exception& e) {
    ctx.error = e.what();
    ctx.opt->force_stop();
  }
}

/// Runs one NLopt solve; returns false and sets `error` on a failure other than the benign
/// "roundoff limited" (x then holds the best point found). `code` receives NLopt's name of the
/// outcome (nlopt_result_to_string: FTOL_REACHED, MAXEVAL_REACHED, FORCED_STOP, ...).
bool run(nlopt::opt& opt, std::vector<double>& x, Context& ctx, std::string& error, bool& timed_out,
         std::string& code) {
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    code = nlopt_result_to_string(static_cast<nlopt_result>(r));
    if (r == nlopt::MAXTIME_REACHED) timed_out = true;
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt_result_to_string(NLOPT_ROUNDOFF_LIMITED);
  } catch (const nlopt::forced_stop&) {
    code = nlopt_result_to_string(NLOPT_FORCED_STOP);
    if (ctx.early && ctx.error.empty()) return true;  // converged at an inner iterate
    if (ctx.out_of_time && ctx.error.empty()) {       // x holds the best point found
      timed_out = true;
      return true;
    }
    error = ctx.error.empty() ? "solver stopped" : ctx.error;
    return false;
  } catch (const std::invalid_argument& e) {
    code = nlopt_result_to_string(NLOPT_INVALID_ARGS);
    error = std::string("nlopt: invalid argument: ") + e.what();
    return false;
  } catch (const std::bad_alloc&) {
    code = nlopt_result_to_string(NLOPT_OUT_OF_MEMORY);
    error = "nlopt: out of memory";
    return false;
  } catch (const std::runtime_error& e) {
    code = nlopt_result_to_string(NLOPT_FAILURE);
    // NLOPT_FAILURE, typically L-BFGS's line search giving up: x holds the best point found, and
    // the outer loop (or the final checks) decide what it is worth.
    if (!ctx.error.empty()) {
      error = ctx.error;
      return false;
    }
    log::debug(std::string("nlopt: ") + e.what() + "; continuing from the best point");
  }
  if (!ctx.error.empty()) {
    error = ctx.error;
    return false;
  }
  return true;
}

/// The factor that makes L-BFGS's first trial step, x - factor grad, the minimiser of the
/// quadratic through f along the steepest descent at x (curvature from one probe 1 um away).
/// L-BFGS starts each solve with the identity as its inverse Hessian, and on short stretches
/// between cusps the penalty's curvature reaches ~1e7 while the gradient is ~1e2: the first
/// trial lands metres away and NLopt's line search gives up (FAILURE) before shrinking the step
/// to the ~1e-5 that descends; every later outer iteration then fails the same way.
double first_step_factor(TrajectoryProblem& problem, const Penalty& pen,
                         const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<double> g(n), probe(n);
  const double f0 = problem.evaluate(x.data(), g.data(), &pen);
  double gn2 = 0.0;
  for (double v : g) gn2 += v * v;
  const double gn = std::sqrt(gn2);
  if (!(gn > 0.0) || !std::isfinite(gn)) return 1.0;
  constexpr double kProbe = 1e-6;
  for (std::size_t i = 0; i < n; ++i) probe[i] = x[i] - kProbe * g[i] / gn;
  const double f1 = problem.evaluate(probe.data(), nullptr, &pen);
  const double curvature = 2.0 * (f1 - f0 + kProbe * gn) / (kProbe * kProbe);
  // Not convex along the descent (or lost in rounding): a first step of 1e-4, a hundred probes.
  return std::isfinite(curvature) && curvature > 0.0 ? 1.0 / curvature : 1e-4 / gn;
}

}  // namespace

/// Our PHR outer loop around NLopt's L-BFGS: rho <- min(growth rho, rho_max),
/// lambda <- lambda + rho h, mu <- max(0, mu + rho g), one multiplier per sample and constraint.
DriverOutcome solve_phr(TrajectoryProblem& problem, const config::BackendConfig& be, Context& ctx,
                        std::vector<double>& x, BackendResult& result) {
  DriverOutcome out;
  const unsigned n = static_cast<unsigned>(problem.dim());
  Penalty pen;
  pen.rho = be.phr_rho_init;
  pen.lambda.assign(static_cast<std::size_t>(problem.samples()), 0.0);
  pen.mu.assign(static_cast<std::size_t>(problem.samples()) * kIneqCount, 0.0);
  ctx.penalty = &pen;
  auto inner_solver = [&]() {
    nlopt::opt opt(nlopt::LD_LBFGS, n);
    opt.set_vector_storage(static_cast<unsigned>(be.lbfgs_memory));
    opt.set_min_objective(objective, &ctx);
    opt.set_maxeval(be.inner_max_evaluations);
    opt.set_ftol_rel(be.inner_ftol_rel);
    return opt;
  };
  int at_cap = 0;                   // outer iterations ended with the penalty at its cap
  std::vector<double> best_at_cap;  // the best residual up to each of them
  for (int outer = 0; outer < be.max_outer_iterations; ++outer) {
    nlopt::opt opt = inner_solver();
    ctx.opt = &opt;
    result.outer_iterations = outer + 1;
    // The convergence test is applied at every inner iterate, from the first outer iteration
    // on: an inner solve that reaches it stops there instead of running to its evaluation cap
    // (same criterion; results/README.md "Back end" has the measurements).
    ctx.early_tolerance = be.constraint_tolerance;
    const std::vector<double> x_start = x;
    if (!run(opt, x, ctx, out.error, out.timed_out, result.solver_result)) break;
    if (result.solver_result == "FAILURE" && !ctx.early && !out.timed_out) {
      // The line search gave up: once more from the same point, its first step sized to the
      // problem's curvature (kept for the remaining outer iterations: the stiffness stays).
      x = x_start;
      ctx.objective_factor = first_step_factor(problem, pen, x);
      ctx.evaluations += 2;  // the probe's
      ++result.line_search_retries;
      nlopt::opt retry = inner_solver();
      ctx.opt = &retry;
      if (log::level() <= log::Level::kDebug) {
        char line[112];
        std::snprintf(line, sizeof line,
                      "phr outer %d: line search failed; again with the objective scaled by %.3g",
                      outer, ctx.objective_factor);
        log::debug(line);
      }
      if (!run(retry, x, ctx, out.error, out.timed_out, result.solver_result)) break;
    }
    if (ctx.early) x = ctx.early_x;
    problem.evaluate(x.data(), nullptr, &pen);
    out.residual = problem.last_residual();
    result.trace.push_back({pen.rho, out.residual, ctx.evaluations, problem.cost_terms().time});
    if (log::level() <= log::Level::kDebug) {
      char head[96];
      std::snprintf(head, sizeof head, "phr outer %d: %s, rho %.3g, evaluations %d", outer,
                    result.solver_result.c_str(), pen.rho, ctx.evaluations);
      log::debug(head + describe_residuals(problem, &pen));
    }
    if (out.residual < be.constraint_tolerance) {
      out.converged = true;
      break;
    }
    // A stall: the penalty at its cap and the residual not 2 % below its best of kStallOuter
    // outer iterations ago. More outer iterations do not help there (the rest of the cap was
    // spent on flat residuals); the caller re-solves with more pieces.
    constexpr int kStallOuter = 4;
    if (pen.rho >= be.phr_rho_max) {
      ++at_cap;
      best_at_cap.push_back(
          std::min(out.residual, best_at_cap.empty() ? out.residual : best_at_cap.back()));
      if (at_cap > kStallOuter &&
          best_at_cap.back() > 0.98 * best_at_cap[best_at_cap.size() - 1 - kStallOuter]) {
        out.stalled = true;
        break;
      }
    }
    if (out.timed_out || ctx.budget->exhausted()) {
      out.timed_out = true;
      break;
    }
    const auto& h = problem.equality_values();
    const auto& g = problem.inequality_values();
    for (std::size_t i = 0; i < h.size(); ++i) pen.lambda[i] += pen.rho * h[i];
    for (std::size_t i = 0; i < g.size(); ++i)
      pen.mu[i] = std::max(0.0, pen.mu[i] + pen.rho * g[i]);
    pen.rho = std::min(pen.rho * be.phr_rho_growth, be.phr_rho_max);
  }
  return out;
}

/// NLopt's AUGLAG (Birgin-Martinez PHR) with L-BFGS inside. NLopt's vector constraints take a
/// dense Jacobian, so what it sees is small: per x-y piece, one smooth maximum of each
/// inequality type over the piece's samples and the norm of its side slips
/// (TrajectoryProblem::aggregate_constraints), pieces x 8 rows instead of samples x 9.
DriverOutcome solve_auglag(TrajectoryProblem& problem, const config::BackendConfig& be,
                           Context& ctx, std::vector<double>& x, BackendResult& result) {
  DriverOutcome out;
  const unsigned n = static_cast<unsigned>(problem.dim());
  // Sharpness: a smooth maximum exceeds the piece's maximum by at most ln(N) / rho, here
  // kAggregateSlack of the (normalised) limit: a feasible aggregate is that much conservative
  // at most, where a whole piece runs at the limit.
  constexpr double kAggregateSlack = 0.005;
  ctx.aggregate_rho = std::log(static_cast<double>(problem.samples_per_piece())) / kAggregateSlack;
  // Scale: NLopt starts its penalty at 2 |f| / sum c+^2 clamped to [1e-6, 10]; the constraints
  // scaled by s = sqrt(phr_rho_init / 1e-6) make that at least phr_rho_init in the constraints'
  // own units, where PHR starts (unscaled, AUGLAG started ~1e4 times softer and spent its
  // evaluations growing the penalty: README "Back end" has the sweep).
  constexpr double kNloptMinPenalty = 1e-6;
  ctx.constraint_scale = std::sqrt(be.phr_rho_init / kNloptMinPenalty);
  // Its first outer iterate within tolerance ends the solve (README "Back end", the drivers).
  ctx.early_tolerance = be.constraint_tolerance;
  ctx.early_at_outer_ends = true;
  try {
    nlopt::opt local(nlopt::LD_LBFGS, n);
    local.set_vector_storage(static_cast<unsigned>(be.lbfgs_memory));
    local.set_ftol_rel(be.inner_ftol_rel);
    local.set_maxeval(be.inner_max_evaluations);
    nlopt::opt opt(nlopt::AUGLAG, n);
    ctx.opt = &opt;
    opt.set_local_optimizer(local);
    opt.set_min_objective(objective, &ctx);
    const unsigned m = static_cast<unsigned>(problem.pieces() * TrajectoryProblem::kAggregateRows);
    opt.add_inequality_mconstraint(
        aggregated_constraints, &ctx,
        std::vector<double>(m, ctx.constraint_scale * be.constraint_tolerance));
    opt.set_maxeval(be.auglag_max_evaluations);
    opt.set_ftol_rel(1e-10);  // the tolerance test above ends it; this only guards a stall
    const bool ran = run(opt, x, ctx, out.error, out.timed_out, result.solver_result);
    if (ran && ctx.early) x = ctx.early_x;
    // Value-only evaluations: one at the start, one after each outer iteration.
    result.outer_iterations = std::max(1, ctx.value_only_evaluations - 1);
    if (ran) {
      problem.evaluate(x.data(), nullptr, nullptr);
      out.residual = problem.last_residual();
      out.converged = out.residual < be.constraint_tolerance;
      if (log::level() <= log::Level::kDebug)
        log::debug("auglag: " + result.solver_result + ", outer iterations " +
                   std::to_string(result.outer_iterations) + ", evaluations " +
                   std::to_string(ctx.evaluations) + describe_residuals(problem, nullptr));
    }
  } catch (const std::exception& e) {
    out.error = std::string("nlopt setup: ") + e.what();
  }
  return out;
}

}  // namespace uneven::backend
