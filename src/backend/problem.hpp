#pragma once
// Private to the back end: the trajectory optimisation problem of DESIGN.md section 4 as
// functions of the decision vector x = [interior x-y waypoints, interior yaw waypoints, tau].
#include <Eigen/Core>
#include <vector>

#include "uneven/backend/minco.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::backend {

/// Constraints per sample: one equality (non-holonomic side slip x' sin(yaw) - y' cos(yaw), in
/// m/s) and these inequalities, normalised (dimensionless, <= 0 when met).
enum Ineq { kSpeed, kLonAcc, kLatAcc, kCurvature, kAttitude, kRoughness, kBounds, kIneqCount };

/// The C^2 map from the unconstrained tau to a duration T > 0 (DESIGN.md section 4).
double time_from_tau(double tau);
double dtime_dtau(double tau);
double tau_from_time(double t);

/// Multipliers and penalty of the PHR augmented Lagrangian.
struct Penalty {
  double rho = 1.0;
  std::vector<double> lambda;  ///< per sample (equality)
  std::vector<double> mu;      ///< per sample x kIneqCount
};

struct CostTerms {
  double jerk = 0.0, roughness = 0.0, time = 0.0;
};

class TrajectoryProblem {
 public:
  /// `samples_per_piece` K (K + 1 constraint samples per x-y piece; the dense refinement passes
  /// more than backend.samples_per_piece). `config` must outlive the problem.
  TrajectoryProblem(const InitialGuess& guess, const mapping::TerrainMap& map,
                    const config::BackEndOptions& config, int samples_per_piece);
  TrajectoryProblem(const InitialGuess& guess, const mapping::TerrainMap& map,
                    const config::BackEndOptions& config)
      : TrajectoryProblem(guess, map, config, config.backend.samples_per_piece) {}

  int dim() const { return dim_; }
  int samples() const { return samples_; }
  const Eigen::VectorXd& initial_point() const { return x0_; }

  /// Objective (scaled by 1 / objective_scale) plus, when `penalty` is given, the PHR penalty
  /// terms; gradient into `grad` when non-null. Records the constraint values at x.
  double evaluate(const double* x, double* grad, const Penalty* penalty);

  /// Sets the objective scale 1 / max(1, ||grad f(x)||_inf) at x (the authors' scaling).
  void set_scale_from(const double* x);
  double objective_scale() const { return f_scale_; }

  /// Constraint values recorded by the last evaluate: h[s], g[s * kIneqCount + k].
  const std::vector<double>& equality_values() const { return h_; }
  const std::vector<double>& inequality_values() const { return g_; }
  /// The PHR convergence measure at the last evaluate, max(|h|_inf, |max(g, -mu / rho)|_inf)
  /// with its penalty's multipliers (no penalty: the plain violation, mu = 0).
  double last_residual() const { return residual_; }
  /// Unscaled cost terms of the last evaluate.
  const CostTerms& cost_terms() const { return terms_; }
  /// The unscaled objective of the last evaluate: weighted jerk, roughness and time, no penalty.
  double cost() const;

  /// The constraints aggregated per x-y piece for NLopt's AUGLAG. Per piece, one row per
  /// inequality type: the smooth maximum (Kreisselmeier-Steinhauser) over the piece's samples,
  /// G = max + ln(sum exp(rho (g - max))) / rho, which exceeds the maximum by at most
  /// ln(samples) / rho; then one row for the equality: the Euclidean norm of the piece's side
  /// slips h [m/s], which bounds every |h|. So a row <= tol implies every sample within tol.
  /// `values` gets pieces x kAggregateRows values, `jac` their exact gradients (dense,
  /// row-major): with respect to the piece's coefficients, chained through MINCO's sensitivities.
  /// Records the sample values as evaluate() does.
  static constexpr int kAggregateRows = kIneqCount + 1;
  void aggregate_constraints(const double* x, double rho, std::vector<double>& values,
                             std::vector<double>& jac);
  int pieces() const { return m_; }
  /// Samples per x-y piece (the aggregates' count N).
  int samples_per_piece() const { return k_ + 1; }

  /// The trajectory at x.
  Trajectory trajectory(const double* x);

 private:
  struct SampleIn {
    double x, y, vx, vy, ax, ay, th, om;
  };
  struct SampleGrad {
    double x = 0, y = 0, vx = 0, vy = 0, ax = 0, ay = 0, th = 0, om = 0;
  };
  struct SampleOut {
    double h;
    double g[kIneqCount];
    double sigma;
  };
  /// Intermediate values of one sample, kept from the forward pass for the backward pass.
  struct SampleCache {
    mapping::TerrainSample ts;
    bool x_in, y_in;
    int out_axis;
    double cpx, cpy, svx, svy, cxd, ct, st, sp, vxb, at, an, A, B, W, den;
  };
  /// Constraint values at one sample.
  void forward(const SampleIn& in, SampleOut& out, SampleCache& c) const;
  /// Gradient of w_h h + sum_k w_g[k] g_k + w_sigma phi(sigma) with respect to the sample's inputs.
  void backward(const SampleIn& in, const SampleOut& out, const SampleCache& c, double w_h,
                const double* w_g, double w_sigma, SampleGrad& grad) const;
  void set_parameters(const double* x);
  /// Sample position in time: xy piece i, sample j; yaw piece k and its local fraction.
  void yaw_location(int i, int j, int& k, double& frac) const;

  const mapping::TerrainMap& map_;
  const config::BackEndOptions& cfg_;
  int m_, omega_, k_, dim_, samples_;
  double kappa_max_, f_scale_ = 1.0;
  Minco xy_, yaw_;
  Eigen::VectorXd x0_;
  // Scratch, sized once.
  Eigen::MatrixXd q_xy_, q_yaw_, gd_c_xy_, gd_c_yaw_, gd_q_xy_, gd_q_yaw_;
  Eigen::MatrixXd s_xy_, s_yaw_;  // waypoint sensitivities (aggregate_constraints)
  Eigen::VectorXd t_xy_, t_yaw_, gd_t_xy_, gd_t_yaw_;
  std::vector<double> h_, g_;
  double ts_ = 0.0, residual_ = 0.0;
  CostTerms terms_;
};

}  // namespace uneven::backend
