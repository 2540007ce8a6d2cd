// The two augmented-Lagrangian drivers around NLopt (NLopt stays in this file).
#include "uneven/backend/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlopt.hpp>

#include "problem.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/log.hpp"

namespace uneven::backend {
namespace {

/// Longer than any trajectory on a map: a total time beyond it means the solve diverged [s].
constexpr double kMaxDurationS = 1e4;

double ms_since(std::chrono::steady_clock::time_point t0) { return elapsed_ms(t0); }

/// Shared by the NLopt callbacks: exceptions and non-finite values never cross into NLopt
/// (its C++ wrapper would lose the message); they are recorded and the solver is stopped.
struct Context {
  TrajectoryProblem* problem = nullptr;
  const Penalty* penalty = nullptr;
  nlopt::opt* opt = nullptr;
  int evaluations = 0;
  std::string error;
  // PHR: the convergence test of the outer loop, applied at every inner iterate when on.
  double early_tolerance = 0.0;
  bool early = false;
  std::vector<double> early_x;
  // The safety net: CPU time of this thread, checked after every evaluation (NLopt's own
  // maxtime is wall-clock, which machine load would turn into a different status).
  const CpuBudget* budget = nullptr;
  bool out_of_time = false;
  // AUGLAG: the Jacobians of the last x, shared by the equality and inequality callbacks.
  std::vector<double> last_x, h, h_jac, g, g_jac;
};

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
    const double floor = pen ? -pen->mu[i] / pen->rho : -HUGE_VAL;
    r = std::max(r, std::abs(std::max(g[i], floor)));
  }
  return r;
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& ctx = *static_cast<Context*>(data);
  ++ctx.evaluations;
  try {
    const double f = ctx.problem->evaluate(x, grad, ctx.penalty);
    if (!std::isfinite(f) || (grad && !all_finite(grad, n))) {
      ctx.error = "non-finite objective or gradient";
      ctx.opt->force_stop();
      return HUGE_VAL;
    }
    if (ctx.early_tolerance > 0.0 && residual(*ctx.problem, ctx.penalty) < ctx.early_tolerance) {
      ctx.early = true;
      ctx.early_x.assign(x, x + n);
      ctx.opt->force_stop();
    } else if (ctx.budget && ctx.budget->exhausted()) {
      ctx.out_of_time = true;
      ctx.opt->force_stop();
    }
    return f;
  } catch (const std::exception& e) {
    ctx.error = e.what();
    ctx.opt->force_stop();
    return HUGE_VAL;
  }
}

void refresh_jacobians(Context& ctx, unsigned n, const double* x) {
  if (ctx.last_x.size() == n && std::memcmp(ctx.last_x.data(), x, n * sizeof(double)) == 0) return;
  ctx.problem->constraint_jacobians(x, ctx.h, ctx.h_jac, ctx.g, ctx.g_jac);
  ctx.last_x.assign(x, x + n);
}

/// AUGLAG's constraints: NLopt refuses more equalities than variables, so the non-holonomic
/// equality of each sample becomes the pair h <= 0, -h <= 0 after the inequalities.
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto& ctx = *static_cast<Context*>(data);
  try {
    refresh_jacobians(ctx, n, x);
    const std::size_t ng = ctx.g.size(), nh = ctx.h.size();
    if (m != ng + 2 * nh) throw std::logic_error("constraint count mismatch");
    std::copy(ctx.g.begin(), ctx.g.end(), result);
    for (std::size_t i = 0; i < nh; ++i) {
      result[ng + i] = ctx.h[i];
      result[ng + nh + i] = -ctx.h[i];
    }
    if (grad) {
      std::copy(ctx.g_jac.begin(), ctx.g_jac.end(), grad);
      double* hp = grad + ng * n;
      double* hm = grad + (ng + nh) * n;
      for (std::size_t i = 0; i < nh * n; ++i) {
        hp[i] = ctx.h_jac[i];
        hm[i] = -ctx.h_jac[i];
      }
    }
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

/// One solve from x (updated in place) with the configuration's sample count.
BackendResult solve(const InitialGuess& guess, const mapping::TerrainMap& map,
                    const config::Config& config, std::vector<double>& x, double time_limit_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& be = config.backend;
  BackendResult result;
  TrajectoryProblem problem(guess, map, config);
  const unsigned n = static_cast<unsigned>(problem.dim());
  if (x.empty()) x.assign(problem.initial_point().data(), problem.initial_point().data() + n);
  try {
    problem.set_scale_from(x.data());
  } catch (const std::exception& e) {
    result.message = std::string("evaluating the initial guess failed: ") + e.what();
    return result;
  }
  const CpuBudget budget(time_limit_s);
  Context ctx;
  ctx.budget = &budget;
  ctx.problem = &problem;
  ctx.early_x.reserve(n);  // no allocation inside the callbacks
  std::string error;
  bool timed_out = false;
  bool converged = false;
  double res = 0.0;

  if (be.driver == config::BackendDriver::kPhr) {
    // PHR: rho <- min(growth rho, rho_max), lambda <- lambda + rho h, mu <- max(0, mu + rho g).
    Penalty pen;
    pen.rho = be.phr_rho_init;
    pen.lambda.assign(static_cast<std::size_t>(problem.samples()), 0.0);
    pen.mu.assign(static_cast<std::size_t>(problem.samples()) * kIneqCount, 0.0);
    ctx.penalty = &pen;
    for (int outer = 0; outer < be.max_outer_iterations; ++outer) {
      nlopt::opt opt(nlopt::LD_LBFGS, n);
      ctx.opt = &opt;
      opt.set_vector_storage(static_cast<unsigned>(be.lbfgs_memory));
      opt.set_min_objective(objective, &ctx);
      opt.set_maxeval(be.inner_max_evaluations);
      opt.set_ftol_rel(be.inner_ftol_rel);
      result.outer_iterations = outer + 1;
      // From the second outer iteration on (multipliers in place), the convergence test is
      // applied at every inner iterate: an inner solve that reaches it stops there instead of
      // running to its evaluation cap (same criterion; README "Back end" has the measurement).
      if (outer >= 1) ctx.early_tolerance = be.constraint_tolerance;
      if (!run(opt, x, ctx, error, timed_out, result.solver_result)) break;
      if (ctx.early) x = ctx.early_x;
      problem.evaluate(x.data(), nullptr, &pen);
      res = residual(problem, &pen);
      result.trace.push_back({pen.rho, res, ctx.evaluations, problem.cost_terms().time});
      if (log::level() <= log::Level::kDebug) {
        double hmax = 0.0, gmax[kIneqCount] = {0, 0, 0, 0, 0, 0, 0};
        for (double h : problem.equality_values()) hmax = std::max(hmax, std::abs(h));
        const auto& gv = problem.inequality_values();
        for (std::size_t i = 0; i < gv.size(); ++i)
          gmax[i % kIneqCount] =
              std::max(gmax[i % kIneqCount], std::max(gv[i], -pen.mu[i] / pen.rho));
        char line[256];
        std::snprintf(
            line, sizeof line,
            "phr outer %d: rho %.3g, evaluations %d, residual %.3g (h %.2g; g speed %.2g lon %.2g "
            "lat %.2g curv %.2g att %.2g rough %.2g map %.2g), T %.3f s",
            outer, pen.rho, ctx.evaluations, res, hmax, gmax[0], gmax[1], gmax[2], gmax[3], gmax[4],
            gmax[5], gmax[6], problem.cost_terms().time);
        log::debug(line);
      }
      if (res < be.constraint_tolerance) {
        converged = true;
        break;
      }
      if (timed_out || budget.exhausted()) {
        timed_out = true;
        break;
      }
      const auto& h = problem.equality_values();
      const auto& g = problem.inequality_values();
      for (std::size_t i = 0; i < h.size(); ++i) pen.lambda[i] += pen.rho * h[i];
      for (std::size_t i = 0; i < g.size(); ++i)
        pen.mu[i] = std::max(0.0, pen.mu[i] + pen.rho * g[i]);
      pen.rho = std::min(pen.rho * be.phr_rho_growth, be.phr_rho_max);
    }
  } else {
    // NLopt's AUGLAG (Birgin-Martinez PHR) with L-BFGS inside and vector constraints.
    try {
      nlopt::opt local(nlopt::LD_LBFGS, n);
      local.set_vector_storage(static_cast<unsigned>(be.lbfgs_memory));
      local.set_ftol_rel(1e-10);
      local.set_xtol_rel(1e-10);
      local.set_maxeval(be.inner_max_evaluations);
      nlopt::opt opt(nlopt::AUGLAG, n);
      ctx.opt = &opt;
      opt.set_local_optimizer(local);
      opt.set_min_objective(objective, &ctx);
      const unsigned ns = static_cast<unsigned>(problem.samples());
      const unsigned m = ns * kIneqCount + 2 * ns;
      opt.add_inequality_mconstraint(constraints, &ctx,
                                     std::vector<double>(m, be.constraint_tolerance));
      opt.set_maxeval(be.auglag_max_evaluations);
      opt.set_ftol_rel(1e-10);
      opt.set_xtol_rel(1e-10);
      result.outer_iterations = 1;
      if (run(opt, x, ctx, error, timed_out, result.solver_result)) {
        problem.evaluate(x.data(), nullptr, nullptr);
        res = residual(problem, nullptr);
        converged = res < be.constraint_tolerance;
      }
    } catch (const std::exception& e) {
      error = std::string("nlopt setup: ") + e.what();
    }
  }
  result.evaluations = ctx.evaluations;
  result.residual = res;
  if (!error.empty()) {
    result.status = PlanStatus::kError;
    result.message = error;
    result.time_ms = ms_since(t0);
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
    result.time_ms = ms_since(t0);
    return result;
  }
  result.cost_jerk = problem.cost_terms().jerk;
  result.cost_roughness = problem.cost_terms().roughness;
  result.total_time_s = problem.cost_terms().time;
  result.trajectory = problem.trajectory(x.data());
  result.has_trajectory = true;
  result.assessment = assess(result.trajectory, map, config);
  const double viol = result.assessment.max_rel_violation();
  result.time_ms = ms_since(t0);
  char buf[200];
  if (timed_out && !converged) {
    result.status = PlanStatus::kTimeout;
    std::snprintf(buf, sizeof buf, "CPU time limit %.3g s reached (residual %.3g)", be.time_limit_s,
                  res);
  } else if (viol > 0.02) {
    result.status = PlanStatus::kInfeasible;
    std::snprintf(buf, sizeof buf, "limits violated on dense resampling: %s (residual %.3g)",
                  result.assessment.violated().c_str(), res);
  } else if (!converged) {
    result.status = PlanStatus::kNotConverged;
    std::snprintf(buf, sizeof buf, "residual %.3g above tolerance %.3g after %d outer iterations",
                  res, be.constraint_tolerance, result.outer_iterations);
  } else {
    result.status = PlanStatus::kOk;
    std::snprintf(buf, sizeof buf, "converged (residual %.3g, worst dense violation %.3g)", res,
                  viol);
  }
  result.message = buf;
  return result;
}

}  // namespace

BackendResult optimize(const InitialGuess& guess, const mapping::TerrainMap& map,
                       const config::Config& config) {
  const auto t0 = std::chrono::steady_clock::now();
  if (guess.xy_pieces() < 1 || guess.yaw_pieces() < 1 || !(guess.total_time_s > 0.0)) {
    BackendResult r;
    r.message = "initial guess has no pieces or no duration";
    return r;
  }
  // A limit can be exceeded between the constraint samples (the terrain varies at the grid's
  // scale). Then the solve continues from its result with twice the samples: the decision
  // vector does not depend on the sample count.
  config::Config cfg = config;
  std::vector<double> x;
  BackendResult r;
  int evaluations = 0, outer = 0;
  std::vector<BackendResult::OuterIteration> trace;
  const CpuBudget budget(config.backend.time_limit_s);
  for (int round = 0; round <= config.backend.dense_refinements; ++round) {
    const double left = budget.left_s();
    if (round > 0 && left <= 0.0) break;
    r = solve(guess, map, cfg, x, std::max(1e-3, left));
    evaluations += r.evaluations;
    outer += r.outer_iterations;
    trace.insert(trace.end(), r.trace.begin(), r.trace.end());
    if (r.status != PlanStatus::kInfeasible) break;
    cfg.backend.samples_per_piece = std::min(128, 2 * cfg.backend.samples_per_piece);
  }
  r.evaluations = evaluations;
  r.outer_iterations = outer;
  r.trace = std::move(trace);
  r.time_ms = ms_since(t0);
  return r;
}

namespace {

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

}  // namespace

BackendResult optimize(const std::vector<InitialGuess>& segments, const mapping::TerrainMap& map,
                       const config::Config& config) {
  if (segments.size() == 1) return optimize(segments.front(), map, config);
  const auto t0 = std::chrono::steady_clock::now();
  BackendResult joined;
  if (segments.empty()) {
    joined.message = "initial guess has no segments";
    return joined;
  }
  joined.status = PlanStatus::kOk;
  const CpuBudget budget(config.backend.time_limit_s);
  int worst = -1;
  std::string worst_message;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    // The segments share the time limit; a segment that starts with none left still gets a
    // minimal budget, so that it reports a timeout rather than no trajectory.
    config::Config cfg = config;
    cfg.backend.time_limit_s = std::max(1e-3, budget.left_s());
    if (log::level() <= log::Level::kDebug) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "segment %zu/%zu: %s, %.3f m, %d x-y pieces, initial time %.3f s", i + 1,
                    segments.size(), segments[i].direction < 0 ? "reverse" : "forward",
                    segments[i].length_m, segments[i].xy_pieces(), segments[i].total_time_s);
      log::debug(line);
    }
    const BackendResult r = optimize(segments[i], map, cfg);
    joined.evaluations += r.evaluations;
    joined.outer_iterations += r.outer_iterations;
    joined.trace.insert(joined.trace.end(), r.trace.begin(), r.trace.end());
    joined.residual = std::max(joined.residual, r.residual);
    joined.cost_jerk += r.cost_jerk;
    joined.cost_roughness += r.cost_roughness;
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
      joined.time_ms = ms_since(t0);
      return joined;  // nothing to join: the outcome is this segment's
    }
    joined.trajectory.append(r.trajectory);
  }
  joined.has_trajectory = true;
  joined.assessment = assess(joined.trajectory, map, config);
  const double viol = joined.assessment.max_rel_violation();
  if (joined.status == PlanStatus::kOk && viol > 0.02) {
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
  joined.time_ms = ms_since(t0);
  return joined;
}

}  // namespace uneven::backend
