#pragma once
/// Linear time-varying MPC on the planar kinematic bicycle at the rear axle (DESIGN.md 5, the
/// authors' controller): state (x, y, yaw), inputs (v, steer), prediction along the reference,
/// condensed into a quadratic programme in the input deviations from the feed-forward.
///
/// The QP's unconstrained minimiser comes from a Riccati recursion (mpc_qp.hpp), and is the
/// answer when it satisfies every bound (about 92 % of the periods on desert). Otherwise
/// (tracking.mpc_solver) on the condensed QP with the bounds of |v|, |steer| and of their change
/// per step: `active_set` (default), the exact dual active-set method (dense_qp.hpp; 13
/// iterations per constrained QP on desert); `admm`, the OSQP iteration (alternating direction
/// method of multipliers, as the authors' OSQP; OSQP itself is not packaged in Debian 12),
/// warm-started from the previous period, to 1e-5 (125 iterations); or `slsqp`, NLopt's SLSQP
/// with the change bounds as linear inequalities (about 20x slower than admm, README
/// "Tracking").
#include <Eigen/Core>
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/tracking/reference.hpp"

namespace uneven::tracking {

struct MpcCommand {
  double v = 0.0, steer = 0.0;  ///< first input of the plan: planar speed [m/s], steering [rad]
  double accel = 0.0;           ///< the reference's acceleration now (feed-forward) [m/s^2]
};

struct MpcStats {
  long solves = 0, constrained = 0;  ///< constrained: the closed form violated a bound
  long failures = 0;    ///< ADMM at its iteration cap, or SLSQP error (clipped minimiser used)
  long iterations = 0;  ///< ADMM iterations over all constrained solves
  double total_ms = 0.0, max_ms = 0.0;
  double mean_ms() const { return solves ? total_ms / solves : 0.0; }
};

class MpcController {
 public:
  explicit MpcController(const config::TrackingOptions& config);
  ~MpcController();
  MpcController(const MpcController&) = delete;
  MpcController& operator=(const MpcController&) = delete;

  /// Plans from the measured pose at time t; `prev_v`, `prev_steer` are the last commands.
  MpcCommand solve(double x, double y, double yaw, double t, const Reference& ref, double prev_v,
                   double prev_steer);
  const MpcStats& stats() const { return stats_; }

 private:
  struct Qp;
  std::unique_ptr<Qp> qp_;
  config::TrackingConfig cfg_;
  double wheelbase_, max_steer_;
  MpcStats stats_;
};

}  // namespace uneven::tracking
