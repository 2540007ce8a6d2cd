#pragma once
/// PUTN's NMPC local planner (putn_mpc/scripts/MPC.py; COMPETITORS.md section 1), rolled forward
/// along a path on its own model to give a timed trajectory: horizon N steps of T seconds, the
/// reference the next N path points after the nearest one, Euler steps of a car-like model with
/// the slope factors held over the horizon,
///   x' = v cos(theta) cos(pitch), y' = v sin(theta) cos(roll), theta' = v tan(delta) / L,
/// cost sum_k 0.1 e_k^T Q e_k + u_k^T R u_k + 2 e_N^T Q e_N with Q = diag(q_x, q_y, q_yaw) and
/// R = diag(r_v, r_delta), |v| <= v_max, |delta| <= delta_max, solved by NLopt (L-BFGS with
/// bounds, central-difference gradient, warm-started from the previous solution).
/// Re-planned every `replan_s` (their 0.01 s), the reference being path[nearest + i], i < N, with
/// `nearest` the path point nearest the robot; the first control is applied until the next
/// re-plan through the robot's drive (the motor's acceleration within a_lon, gravity along the
/// slope added: v' = clamp((v_cmd - v) / dt, +-a_lon) - g sin(pitch); steering within its rate),
/// integrated every `dt`. It ends when the goal is within goal_tolerance_m, when the robot, its
/// reference at the path's end, stops getting closer (their node never stops; a car circles), or
/// when it has stood still (below 1 cm/s) for 2 s; then the robot stops. Their model's controls are
/// (v, omega) of a skid-steer robot; for a car, (v, delta).
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "uneven/core/kinematics.hpp"
#include "uneven/core/types.hpp"

namespace uneven::backend {

struct NmpcOptions {
  int horizon = 10;
  double step_s = 0.2;
  double q_x = 1.2, q_y = 1.2, q_yaw = 0.0, r_v = 0.2, r_delta = 0.15;
  double v_max = 0.5, delta_max = 0.5, wheelbase = 0.26, accel = 5.0, steer_rate = 1.5;
  int max_evaluations = 80;
  double goal_tolerance_m = 0.1;
  double replan_s = 0.01;
  double dt = 0.01;
};

/// cos(pitch), cos(roll) and sin(pitch) (> 0 nose up) of the body at a planar pose.
using Attitude = std::function<void(double x, double y, double yaw, double& cos_pitch,
                                    double& cos_roll, double& sin_pitch)>;

struct NmpcResult {
  std::vector<KinematicSample> kinematics;  ///< every dt
  bool reached = false;
  double goal_distance_m = 0.0;    ///< where it ended
  int steps = 0, evaluations = 0;  ///< re-plans, objective evaluations
};

/// Rolls the NMPC along `path` (points about v_max T apart) from `start`, at most `max_steps`
/// re-plans.
NmpcResult nmpc_rollout(const std::vector<Eigen::Vector2d>& path, const Pose2& start,
                        const Attitude& attitude, const NmpcOptions& options, int max_steps);

/// The horizon's cost of the controls `u` (v_0, delta_0, v_1, ...) from `state` (x, y, yaw)
/// against the reference points `ref` (horizon of them), with the slope factors given.
double nmpc_cost(const std::vector<double>& u, const Eigen::Vector3d& state,
                 const std::vector<Eigen::Vector2d>& ref, double cos_pitch, double cos_roll,
                 const NmpcOptions& options);

}  // namespace uneven::backend
