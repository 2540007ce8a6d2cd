#pragma once
/// Back end: MINCO trajectory optimisation on the terrain with an NLopt-based augmented
/// Lagrangian (DESIGN.md section 4). NLopt stays inside this module's .cpp files.
#include <string>
#include <vector>

#include "uneven/backend/assess.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/status.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::backend {

struct BackendResult {
  /// kOk: converged (every normalised residual below backend.constraint_tolerance) and within
  /// 2 % of every limit on dense resampling. kNotConverged: the residual stayed above the
  /// tolerance although the dense check passes. kInfeasible: limits violated by more than 2 %.
  /// kTimeout: backend.time_limit_s reached. kError: the solver failed (message says how).
  PlanStatus status = PlanStatus::kError;
  std::string message;
  bool has_trajectory = false;  ///< the best accepted iterate (also for kNotConverged, kInfeasible)
  Trajectory trajectory;
  Assessment assessment;  ///< dense resampling of `trajectory`
  /// The samples behind `assessment` (every kDenseStep_s and at the end): computed once, shared
  /// by the tracking reference and trajectory.csv.
  std::vector<KinematicSample> kinematics;
  std::vector<DenseSample> dense;
  int outer_iterations = 0;  ///< PHR outer iterations (AUGLAG: 1, its own are not reported)
  /// NLopt's outcome of the last solve (the last inner L-BFGS for PHR, AUGLAG's own; of a path
  /// with cusps, the segment whose status is reported): its name
  /// from nlopt_result_to_string, e.g. FTOL_REACHED, MAXEVAL_REACHED, FORCED_STOP (our callback
  /// stopped it: an inner iterate met the tolerance, or the CPU budget ran out), FAILURE.
  std::string solver_result;
  /// PHR, per outer iteration: penalty, residual after it, evaluations so far, trajectory time.
  struct OuterIteration {
    double rho, residual;
    int evaluations;
    double total_time_s;
  };
  std::vector<OuterIteration> trace;
  /// PHR: inner solves run again after NLopt's line search gave up (FAILURE), with the first
  /// step sized to the problem's curvature.
  int line_search_retries = 0;
  /// Re-solves with twice the pieces after a not-converged solve (backend.stall_refinements),
  /// and of them those that ended ok.
  int stall_refinements = 0, stall_rescues = 0;
  int evaluations = 0;  ///< objective evaluations
  double time_ms = 0.0;
  double residual = 0.0;  ///< final normalised constraint residual at the samples
  double cost_jerk = 0.0, cost_roughness = 0.0, total_time_s = 0.0;
  /// The objective (weighted jerk + roughness + time, no penalty) at the initial guess and at the
  /// returned trajectory; of a path with cusps, summed over the segments.
  double cost_initial = 0.0, cost_final = 0.0;
};

/// The path length that one backend.time_limit_s covers: the pipeline gives a longer path
/// time_limit_s x length / this [m].
constexpr double kTimeLimitLength_m = 20.0;

/// Optimises from the initial guess with backend.driver. Never throws for algorithm outcomes.
BackendResult optimize(const InitialGuess& guess, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config);

/// Optimises a path with cusps: one guess per direction of travel (frontend::
/// make_initial_guesses), each solved in order within one backend.time_limit_s, and joined into
/// one trajectory (continuous position, yaw and velocity; the robot stops at each cusp). The
/// status is the worst segment's (error, timeout, infeasible, not converged, ok, in that order);
/// the assessment, costs and counts are the joined trajectory's. One guess = optimize(guess).
BackendResult optimize(const std::vector<InitialGuess>& segments, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config);
/// The same within `time_limit_s` of CPU time instead of backend.time_limit_s (the pipeline
/// scales the limit with the path's length).
BackendResult optimize(const std::vector<InitialGuess>& segments, const mapping::TerrainMap& map,
                       const config::BackEndOptions& config, double time_limit_s);

}  // namespace uneven::backend
