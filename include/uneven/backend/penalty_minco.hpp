#pragma once
/// The trajectory optimiser of Wang et al. (arXiv 2302.03323; 3D2M-planner
/// back_end_optimizer.cpp; COMPETITORS.md section 2): a minimum-jerk MINCO in (x, y, z) whose
/// pieces share one duration T = expC2(tau), minimised by L-BFGS (NLopt) over the interior
/// waypoints and tau, with pure penalties sampled K + 1 times per piece (trapezoid weights):
///   cost = jerk energy + rho_T N T
///        + sum (T / K) w_j [rho_P (clearance - d)^3 where d < clearance          (obstacles)
///                           + 0.3 rho_P (a ln(1 + F))^3, a = 2 clearance / ln 401   (terrain)
///                           + rho_V (|v|^2 - v_max^2)^3_+ + rho_A (|a|^2 - a_max^2)^3_+]
/// with d the obstacle distance and F the penalty field of a mapping::SurfaceGrid at (x, y).
/// Nothing constrains curvature or the non-holonomic motion: a car follows the velocity's
/// heading (their yaw-rate term is commented out).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "uneven/core/trajectory.hpp"
#include "uneven/mapping/surface.hpp"

namespace uneven::backend {

struct PenaltyMincoOptions {
  int samples_per_piece = 8;
  double clearance_m = 1.5;
  double rho_time = 1000.0, rho_obstacle = 20000.0, rho_velocity = 1000.0,
         rho_acceleration = 1000.0;
  double v_max = 0.5, a_max = 5.0;  ///< the robot's limits [m/s, m/s^2]
  int max_evaluations = 1000;
  double ftol_rel = 1e-6;
  double time_limit_s = 2.0;  ///< CPU-time safety net [s]
};

/// T(tau) = (tau^2 / 2 + tau + 1) for tau > 0, 1 / (tau^2 / 2 - tau + 1) otherwise: positive,
/// C^2 and unbounded both ways; and its derivative.
double exp_c2(double tau);
double exp_c2_derivative(double tau);
/// The tau with exp_c2(tau) = t (> 0).
double log_c2(double t);

/// The problem: boundary states (3 x 3 each: position, velocity, acceleration rows of x, y, z)
/// and N pieces over `surface`. Variables: 3 (N - 1) interior waypoint coordinates (x, y, z
/// of waypoint 1, then of waypoint 2, ...) followed by tau.
class PenaltyMinco {
 public:
  PenaltyMinco(const mapping::SurfaceGrid& surface, const PenaltyMincoOptions& options,
               const Eigen::Matrix3d& head, const Eigen::Matrix3d& tail, int pieces);
  int variables() const { return 3 * (pieces_ - 1) + 1; }
  int pieces() const { return pieces_; }
  /// The cost at `x` and, when `grad` is non-null, its gradient (variables() entries).
  double cost(const double* x, double* grad);
  /// The penalty part of the last cost() (the rest is jerk and time).
  double last_penalty() const { return last_penalty_; }
  /// The trajectory of `x`: 3 channels (x, y, z), all pieces of duration exp_c2(tau).
  PiecewiseQuintic trajectory(const double* x);

 private:
  const mapping::SurfaceGrid& surface_;
  PenaltyMincoOptions options_;
  int pieces_;
  class Impl;
  std::shared_ptr<Impl> impl_;
  double last_penalty_ = 0.0;
};

struct PenaltyMincoResult {
  bool ok = false;  ///< a trajectory was produced (false: message says why)
  std::string message;
  PiecewiseQuintic trajectory;  ///< 3 channels (x, y, z)
  std::string solver_result;    ///< NLopt's outcome by name
  int evaluations = 0;
  double cost_initial = 0.0, cost_final = 0.0;
};

/// Minimises from the waypoints `points` (first = start, last = goal, N + 1 of them; only the
/// interior ones move) and the per-piece duration `piece_time_s`.
PenaltyMincoResult optimize_penalty_minco(const mapping::SurfaceGrid& surface,
                                          const PenaltyMincoOptions& options,
                                          const std::vector<Eigen::Vector3d>& points,
                                          const Eigen::Vector3d& start_velocity,
                                          const Eigen::Vector3d& goal_velocity,
                                          double piece_time_s);

}  // namespace uneven::backend
