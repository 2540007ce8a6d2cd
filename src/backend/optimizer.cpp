// The two augmented-Lagrangian drivers around NLopt (NLopt stays in this file).
#include "uneven/backend/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlopt.hpp>
#include <optional>

#include "problem.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/log.hpp"

namespace uneven::backend {
namespace {

/// Longer than any trajectory on a map: a total time beyond it means the solve diverged [s].
constexpr double kMaxDurationS = 1e4;

/// Shared by the NLopt callbacks: exceptions and non-finite values never cross into NLopt
/// (its C++ wrapper would lose the message); they are recorded and the solver is stopped.
struct Context {
  TrajectoryProblem* problem = nullptr;
  const Penalty* penalty = nullptr;
  nlopt::opt* opt = nullptr;
  int evaluations = 0, value_only_evaluations = 0;
  std::string error;
  // The convergence test applied during a solve when on (> 0): residual(problem, penalty) below
  // it stops the solve at x. PHR tests every inner iterate; AUGLAG, which keeps its multipliers
  // to itself (penalty null: plain violation), only the end of each of its outer iterations
  // (a value-only objective call after the first).
  double early_tolerance = 0.0;
  bool early_at_outer_ends = false;
  bool early = false;
  std::vector<double> early_x;
  // The safety net: CPU time of this thread, checked after every kBudgetStride-th evaluation
  // (NLopt's own maxtime is wall-clock, which machine load would turn into a different status).
  const CpuBudget* budget = nullptr;
  bool out_of_time = false;
  // PHR: the factor NLopt's objective (value and gradient) is multiplied by; 1 until a line
  // search fails (solve_phr, first_step_factor).
  double objective_factor = 1.0;
  // AUGLAG: the aggregates' sharpness and scale, their values and Jacobian at last_x.
  double aggregate_rho = 0.0, constraint_scale = 1.0;
  std::vector<double> last_x, values, jac;
};

// Reading a thread's CPU clock is a system call (no vDSO path), 3 % of the back end's time when
// made after every evaluation; every 8th overshoots a budget by under half a millisecond.
constexpr int kBudgetStride = 8;

bool all_finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// max(|h|_inf, |max(g, -mu / rho)|_inf): the PHR convergence measure (mu = 0: plain violation).
double residual(const TrajectoryProblem& p, const Penalty* pen) {
  double r = 0.0;
  for (double h : p.equality_values()) r = std::max(r, std::abs(h));
  const auto& g = p.inequality_values();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double floor = pen ? -pen->mu[i] / pen->rho : 0.0;
    r = std::max(r, std::abs(std::max(g[i], floor)));
  }
  return r;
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
                residual(problem, pen), hmax, gmax[0], gmax[1], gmax[2], gmax[3], gmax[4], gmax[5],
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
    if (test_here && residual(*ctx.problem, ctx.penalty) < ctx.early_tolerance) {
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

}  // namespace

namespace {

/// What a driver leaves for the final checks.
struct DriverOutcome {
  bool converged = false, timed_out = false;
  bool stalled = false;  ///< PHR stopped early: the residual stopped falling at the penalty cap
  double residual = 0.0;
  std::string error;
};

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
    out.residual = residual(problem, &pen);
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
      out.residual = residual(problem, nullptr);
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

/// One solve from x (updated in place) with `samples_per_piece` and `time_limit_s` of CPU time
/// (`stated_limit_s`: the limit a timeout message names).
BackendResult solve(const InitialGuess& guess, const mapping::TerrainMap& map,
                    const config::BackEndOptions& config, std::vector<double>& x,
                    int samples_per_piece, double time_limit_s, double stated_limit_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& be = config.backend;
  BackendResult result;
  TrajectoryProblem problem(guess, map, config, samples_per_piece);
  const unsigned n = static_cast<unsigned>(problem.dim());
  if (x.empty()) x.assign(problem.initial_point().data(), problem.initial_point().data() + n);
  try {
    problem.set_scale_from(x.data());
    result.cost_initial = problem.cost();
  } catch (const std::exception& e) {
    result.message = std::string("evaluating the initial guess failed: ") + e.what();
    return result;
  }
  const CpuBudget budget(time_limit_s);
  Context ctx;
  ctx.budget = &budget;
  ctx.problem = &problem;
  ctx.early_x.reserve(n);  // no allocation inside the callbacks
  const DriverOutcome out = be.driver == config::BackendDriver::kPhr
                                ? solve_phr(problem, be, ctx, x, result)
                                : solve_auglag(problem, be, ctx, x, result);
  const double res = out.residual;
  result.evaluations = ctx.evaluations;
  result.residual = res;
  if (!out.error.empty()) {
    result.status = PlanStatus::kError;
    result.message = out.error;
    result.time_ms = elapsed_ms(t0);
    return result;
  }
  // The returned trajectory is the final accepted iterate, re-checked densely.
  problem.evaluate(x.data(), nullptr, nullptr);
  if (!(problem.cost_terms().time < kMaxDurationS)) {
    // A diverged time would make the dense check allocate without bound.
    char buf[128];
    std::snprintf(buf, sizeof buf, "the total time diverged (%.3g s; the initial guess had %.3g s)",
                  problem.cost_terms().time, guess.total_time_s);
    result.status = PlanStatus::kError;
    result.message = buf;
    result.time_ms = elapsed_ms(t0);
    return result;
  }
  result.cost_final = problem.cost();
  result.cost_jerk = problem.cost_terms().jerk;
  result.cost_roughness = problem.cost_terms().roughness;
  result.total_time_s = problem.cost_terms().time;
  result.trajectory = problem.trajectory(x.data());
  result.has_trajectory = true;
  result.kinematics = sample_kinematics(result.trajectory, kDenseStep_s);
  result.assessment = assess(result.kinematics, map, config, &result.dense);
  const double viol = result.assessment.max_rel_violation();
  result.time_ms = elapsed_ms(t0);
  char buf[200];
  if (out.timed_out && !out.converged) {
    result.status = PlanStatus::kTimeout;
    std::snprintf(buf, sizeof buf, "CPU time limit %.3g s reached (residual %.3g)", stated_limit_s,
                  res);
  } else if (viol > kDenseTolerance) {
    result.status = PlanStatus::kInfeasible;
    std::snprintf(buf, sizeof buf, "limits violated on dense resampling: %s (residual %.3g)",
                  result.assessment.violated().c_str(), res);
  } else if (!out.converged) {
    result.status = PlanStatus::kNotConverged;
    std::snprintf(buf, sizeof buf, "residual %.3g above tolerance %.3g after %d outer iterations%s",
                  res, be.constraint_tolerance, result.outer_iterations,
                  out.stalled ? " (stalled at the penalty cap)" : "");
  } else {
    result.status = PlanStatus::kOk;
    std::snprintf(buf, sizeof buf, "converged (residual %.3g, worst dense violation %.3g)", res,
                  viol);
  }
  result.message = buf;
  return result;
}

/// Worse outcomes first: the joined trajectory carries its worst segment's status.
int severity(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return 0;
    case PlanStatus::kNotConverged:
      return 1;
    case PlanStatus::kInfeasible:
      return 2;
    case PlanStatus::kTimeout:
      return 3;
    default:
      return 4;
  }
}

/// The guess for a re-solve with twice the pieces: the not-converged result sampled at the new
/// piece boundaries (uniform in time, as the problem's pieces), or without a trajectory the
/// guess's own waypoints with midpoints between them.
InitialGuess refined_guess(const InitialGuess& guess, const BackendResult& r) {
  InitialGuess g = guess;
  const int m = 2 * guess.xy_pieces(), omega = 2 * guess.yaw_pieces();
  g.xy.assign(static_cast<std::size_t>(m) + 1, Eigen::Vector2d::Zero());
  g.yaw.assign(static_cast<std::size_t>(omega) + 1, 0.0);
  if (r.has_trajectory && r.total_time_s > 0.0) {
    const double T = r.trajectory.duration();
    g.total_time_s = T;
    for (int i = 0; i <= m; ++i)
      g.xy[static_cast<std::size_t>(i)] = r.trajectory.xy.eval(T * i / m, 0).head<2>();
    for (int i = 0; i <= omega; ++i)
      g.yaw[static_cast<std::size_t>(i)] = r.trajectory.yaw.eval(T * i / omega, 0)[0];
  } else {
    for (int i = 0; i <= m; ++i)
      g.xy[static_cast<std::size_t>(i)] = 0.5 * (guess.xy[static_cast<std::size_t>(i / 2)] +
                                                 guess.xy[static_cast<std::size_t>((i + 1) / 2)]);
    for (int i = 0; i <= omega; ++i)
      g.yaw[static_cast<std::size_t>(i)] = 0.5 * (guess.yaw[static_cast<std::size_t>(i / 2)] +
                                                  guess.yaw[static_cast<std::size_t>((i + 1) / 2)]);
  }
  // The ends stay exactly the segment's.
  g.xy.front() = guess.xy.front();
  g.xy.back() = guess.xy.back();
  g.yaw.front() = guess.yaw.front();
  g.yaw.back() = guess.yaw.back();
  return g;
}

/// optimize() within `time_limit_s` of CPU time.
BackendResult optimize_within(const InitialGuess& guess, const mapping::TerrainMap& map,
                              const config::BackEndOptions& config, double time_limit_s) {
  const auto t0 = std::chrono::steady_clock::now();
  if (guess.xy_pieces() < 1 || guess.yaw_pieces() < 1 || !(guess.total_time_s > 0.0)) {
    BackendResult r;
    r.message = "initial guess has no pieces or no duration";
    return r;
  }
  BackendResult r;
  int evaluations = 0, outer = 0, retries = 0, refinements = 0;
  double cost_initial = 0.0;
  std::vector<BackendResult::OuterIteration> trace;
  const CpuBudget budget(time_limit_s);
  InitialGuess current = guess;
  std::optional<BackendResult> kept;  // the not-converged result a re-solve started from
  for (int stall = 0;; ++stall) {
    // A limit can be exceeded between the constraint samples (the terrain varies at the grid's
    // scale). Then the solve continues from its result with twice the samples: the decision
    // vector does not depend on the sample count.
    int samples_per_piece = config.backend.samples_per_piece;
    std::vector<double> x;
    for (int round = 0; round <= config.backend.dense_refinements; ++round) {
      const double left = budget.left_s();
      if ((round > 0 || stall > 0) && left <= 0.0) break;
      r = solve(current, map, config, x, samples_per_piece, std::max(1e-3, left), time_limit_s);
      if (round == 0 && stall == 0) cost_initial = r.cost_initial;
      evaluations += r.evaluations;
      outer += r.outer_iterations;
      retries += r.line_search_retries;
      trace.insert(trace.end(), r.trace.begin(), r.trace.end());
      if (r.status != PlanStatus::kInfeasible) break;
      samples_per_piece = std::min(128, 2 * samples_per_piece);
    }
    // A residual that stalls just above the tolerance (side slip on a short stretch at a cusp,
    // with a curvature limit active) is a lack of freedom, not of iterations: twice the pieces,
    // from the result, measured to rescue most such segments (results/README.md, issue 33).
    if (r.status != PlanStatus::kNotConverged || stall >= config.backend.stall_refinements ||
        budget.left_s() <= 0.0)
      break;
    if (log::level() <= log::Level::kDebug) {
      char line[128];
      std::snprintf(line, sizeof line,
                    "not converged (residual %.3g) with %d x-y pieces: again with %d", r.residual,
                    current.xy_pieces(), 2 * current.xy_pieces());
      log::debug(line);
    }
    current = refined_guess(current, r);
    ++refinements;
    kept = r;
  }
  // A re-solve that ended worse than not converged (a timeout, a dense violation) gives way to
  // the result it started from.
  if (kept && severity(r.status) > severity(kept->status)) r = std::move(*kept);
  r.evaluations = evaluations;
  r.cost_initial = cost_initial;
  r.outer_iterations = outer;
  r.line_search_retries = retries;
  r.stall_refinements = refinements;
  r.stall_rescues = refinements > 0 && r.status == PlanStatus::kOk ? 1 : 0;
  r.trace = std::move(trace);
  r.time_ms = elapsed_ms(t0);
  return r;
}

}  // namespace

BackendResult optimize(const InitialGuess& guess, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config) {
  return optimize_within(guess, map, config, config.backend.time_limit_s);
}

BackendResult optimize(const std::vector<InitialGuess>& segments, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config) {
  return optimize(segments, map, config, config.backend.time_limit_s);
}

BackendResult optimize(const std::vector<InitialGuess>& segments, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config, double time_limit_s) {
  if (segments.size() == 1) return optimize_within(segments.front(), map, config, time_limit_s);
  const auto t0 = std::chrono::steady_clock::now();
  BackendResult joined;
  if (segments.empty()) {
    joined.message = "initial guess has no segments";
    return joined;
  }
  joined.status = PlanStatus::kOk;
  const CpuBudget budget(time_limit_s);
  int worst = -1;
  std::string worst_message;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    // The segments share the time limit; a segment that starts with none left still gets a
    // minimal budget, so that it reports a timeout rather than no trajectory.
    const double limit_s = std::max(1e-3, budget.left_s());
    if (log::level() <= log::Level::kDebug) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "segment %zu/%zu: %s, %.3f m, %d x-y pieces, initial time %.3f s", i + 1,
                    segments.size(), segments[i].direction < 0 ? "reverse" : "forward",
                    segments[i].length_m, segments[i].xy_pieces(), segments[i].total_time_s);
      log::debug(line);
    }
    const BackendResult r = optimize_within(segments[i], map, config, limit_s);
    joined.evaluations += r.evaluations;
    joined.outer_iterations += r.outer_iterations;
    joined.line_search_retries += r.line_search_retries;
    joined.stall_refinements += r.stall_refinements;
    joined.stall_rescues += r.stall_rescues;
    joined.trace.insert(joined.trace.end(), r.trace.begin(), r.trace.end());
    joined.residual = std::max(joined.residual, r.residual);
    joined.cost_jerk += r.cost_jerk;
    joined.cost_roughness += r.cost_roughness;
    joined.cost_initial += r.cost_initial;
    joined.cost_final += r.cost_final;
    joined.total_time_s += r.total_time_s;
    const std::string where = "segment " + std::to_string(i + 1) + "/" +
                              std::to_string(segments.size()) +
                              (segments[i].direction < 0 ? " (reverse)" : " (forward)");
    if (severity(r.status) > worst) {
      worst = severity(r.status);
      joined.status = r.status;
      joined.solver_result = r.solver_result;
      worst_message = where + ": " + r.message;
    }
    if (!r.has_trajectory) {
      joined.message = worst_message;
      joined.time_ms = elapsed_ms(t0);
      return joined;  // nothing to join: the outcome is this segment's
    }
    joined.trajectory.append(r.trajectory);
  }
  joined.has_trajectory = true;
  joined.kinematics = sample_kinematics(joined.trajectory, kDenseStep_s);
  joined.assessment = assess(joined.kinematics, map, config, &joined.dense);
  const double viol = joined.assessment.max_rel_violation();
  if (joined.status == PlanStatus::kOk && viol > kDenseTolerance) {
    // Each segment passed on its own; a join cannot add a violation, but the check is the contract.
    joined.status = PlanStatus::kInfeasible;
    worst_message = "limits violated on dense resampling: " + joined.assessment.violated();
  }
  char buf[160];
  const int reverse = static_cast<int>(std::count_if(
      segments.begin(), segments.end(), [](const InitialGuess& g) { return g.direction < 0; }));
  if (joined.status == PlanStatus::kOk) {
    std::snprintf(
        buf, sizeof buf,
        "converged in %zu segments (%d reverse; residual %.3g, worst dense violation %.3g)",
        segments.size(), reverse, joined.residual, viol);
    joined.message = buf;
  } else {
    joined.message = worst_message;
  }
  joined.time_ms = elapsed_ms(t0);
  return joined;
}

}  // namespace uneven::backend
