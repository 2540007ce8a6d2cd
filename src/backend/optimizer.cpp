// One back-end solve and its checks (dense resampling, stall and sample refinements, joining the
// direction segments); the drivers around NLopt are in drivers.cpp.
#include "uneven/backend/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "drivers.hpp"
#include "problem.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/log.hpp"

namespace uneven::backend {
namespace {

/// Longer than any trajectory on a map: a total time beyond it means the solve diverged [s].
constexpr double kMaxDurationS = 1e4;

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
