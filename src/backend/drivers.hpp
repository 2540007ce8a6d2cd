#pragma once
// Private to the back end: the two augmented-Lagrangian drivers around NLopt (our PHR outer loop
// with L-BFGS inside, and NLopt's AUGLAG), which optimizer.cpp runs and checks. NLopt stays in
// drivers.cpp.
#include <string>
#include <vector>

#include "problem.hpp"
#include "uneven/backend/optimizer.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/clock.hpp"

namespace nlopt {
class opt;
}

namespace uneven::backend {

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

/// What a driver leaves for the final checks.
struct DriverOutcome {
  bool converged = false, timed_out = false;
  bool stalled = false;  ///< PHR stopped early: the residual stopped falling at the penalty cap
  double residual = 0.0;
  std::string error;
};

/// Our PHR outer loop around NLopt's L-BFGS: rho <- min(growth rho, rho_max),
/// lambda <- lambda + rho h, mu <- max(0, mu + rho g), one multiplier per sample and constraint.
DriverOutcome solve_phr(TrajectoryProblem& problem, const config::BackendConfig& be, Context& ctx,
                        std::vector<double>& x, BackendResult& result);

/// NLopt's AUGLAG (Birgin-Martinez PHR) with L-BFGS inside. NLopt's vector constraints take a
/// dense Jacobian, so what it sees is small: per x-y piece, one smooth maximum of each
/// inequality type over the piece's samples and the norm of its side slips
/// (TrajectoryProblem::aggregate_constraints), pieces x 8 rows instead of samples x 9.
DriverOutcome solve_auglag(TrajectoryProblem& problem, const config::BackendConfig& be,
                           Context& ctx, std::vector<double>& x, BackendResult& result);

}  // namespace uneven::backend
