#include "uneven/backend/nmpc_rollout.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

namespace uneven::backend {

double nmpc_cost(const std::vector<double>& u, const Eigen::Vector3d& state,
                 const std::vector<Eigen::Vector2d>& ref, double cp, double cr,
                 const NmpcOptions& o) {
  double x = state.x(), y = state.y(), th = state.z(), cost = 0.0;
  const int n = o.horizon;
  for (int k = 0; k < n; ++k) {
    const double v = u[static_cast<std::size_t>(2 * k)], d = u[static_cast<std::size_t>(2 * k + 1)];
    cost += o.r_v * v * v + o.r_delta * d * d;
    x += o.step_s * v * std::cos(th) * cp;
    y += o.step_s * v * std::sin(th) * cr;
    th += o.step_s * v * std::tan(d) / o.wheelbase;
    const Eigen::Vector2d& r = ref[static_cast<std::size_t>(k)];
    const double ex = x - r.x(), ey = y - r.y();
    const double e = o.q_x * ex * ex + o.q_y * ey * ey;  // q_yaw: their yaw weight is 0
    cost += (k + 1 < n ? 0.1 : 2.0) * e;
  }
  return cost;
}

namespace {

struct Problem {
  Eigen::Vector3d state;
  std::vector<Eigen::Vector2d> ref;
  double cp = 1.0, cr = 1.0;
  const NmpcOptions* o = nullptr;
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  std::vector<double> u(x, x + n);
  const double f = nmpc_cost(u, p->state, p->ref, p->cp, p->cr, *p->o);
  ++p->evaluations;
  if (grad) {
    // Central differences: the solutions of successive re-plans must agree (one-sided ones let
    // the speed command chatter between them).
    for (unsigned i = 0; i < n; ++i) {
      const double h = 1e-6, keep = u[i];
      u[i] = keep + h;
      const double up = nmpc_cost(u, p->state, p->ref, p->cp, p->cr, *p->o);
      u[i] = keep - h;
      const double down = nmpc_cost(u, p->state, p->ref, p->cp, p->cr, *p->o);
      u[i] = keep;
      grad[i] = (up - down) / (2.0 * h);
    }
  }
  return f;
}

}  // namespace

NmpcResult nmpc_rollout(const std::vector<Eigen::Vector2d>& path, const Pose2& start,
                        const Attitude& attitude, const NmpcOptions& o, int max_steps) {
  NmpcResult r;
  const unsigned n = static_cast<unsigned>(2 * o.horizon);
  nlopt::opt opt(nlopt::LD_LBFGS, n);
  std::vector<double> lo(n), hi(n);
  for (int k = 0; k < o.horizon; ++k) {
    lo[static_cast<std::size_t>(2 * k)] = -o.v_max;
    hi[static_cast<std::size_t>(2 * k)] = o.v_max;
    lo[static_cast<std::size_t>(2 * k + 1)] = -o.delta_max;
    hi[static_cast<std::size_t>(2 * k + 1)] = o.delta_max;
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(o.max_evaluations);
  opt.set_ftol_rel(1e-12);
  Problem prob;
  prob.o = &o;
  opt.set_min_objective(objective, &prob);

  double x = start.x, y = start.y, th = start.yaw, v = 0.0, delta = 0.0, t = 0.0, vdot = 0.0;
  std::vector<double> u(n, 0.0);
  auto sample = [&]() {
    double cp = 1.0, cr = 1.0, sp = 0.0;
    attitude(x, y, th, cp, cr, sp);
    const double w = v * std::tan(delta) / o.wheelbase;
    const double vx = v * std::cos(th) * cp, vy = v * std::sin(th) * cr;
    const double ax = (vdot * std::cos(th) - v * std::sin(th) * w) * cp;
    const double ay = (vdot * std::sin(th) + v * std::cos(th) * w) * cr;
    r.kinematics.push_back({t, x, y, th, vx, vy, ax, ay, w});
  };
  auto advance = [&](double v_cmd, double d_cmd, double duration) {
    const int steps = std::max(1, static_cast<int>(std::lround(duration / o.dt)));
    for (int s = 0; s < steps; ++s) {
      double cp = 1.0, cr = 1.0, sp = 0.0;
      attitude(x, y, th, cp, cr, sp);
      // The drive: the motor's acceleration within a_lon, gravity along the slope added.
      const double motor = std::clamp((v_cmd - v) / o.dt, -o.accel, o.accel);
      vdot = motor - 9.81 * sp;
      if (v_cmd == 0.0 && std::abs(v) <= std::abs(vdot) * o.dt) vdot = -v / o.dt;  // holds at 0
      const double dd = std::clamp(d_cmd - delta, -o.steer_rate * o.dt, o.steer_rate * o.dt);
      x += o.dt * v * std::cos(th) * cp;
      y += o.dt * v * std::sin(th) * cr;
      th += o.dt * v * std::tan(delta) / o.wheelbase;
      v = std::clamp(v + vdot * o.dt, -o.v_max, o.v_max);
      delta += dd;
      t += o.dt;
      sample();
    }
  };
  sample();
  const Eigen::Vector2d goal = path.back();
  double previous = 1e300, still_s = 0.0;
  for (r.steps = 0; r.steps < max_steps; ++r.steps) {
    const double to_goal = (Eigen::Vector2d(x, y) - goal).norm();
    if (to_goal < o.goal_tolerance_m) {
      r.reached = true;
      break;
    }
    // Their reference: the nearest path point and the N - 1 after it.
    std::size_t nearest = 0;
    double best = 1e300;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const double d = (path[i] - Eigen::Vector2d(x, y)).squaredNorm();
      if (d < best) {
        best = d;
        nearest = i;
      }
    }
    if (nearest + 1 >= path.size() && to_goal >= previous) break;  // past the goal: it would circle
    previous = to_goal;
    // Stopped for 2 s: it will not move again (the optimum is to stand still).
    still_s = std::abs(v) < 0.01 ? still_s + o.replan_s : 0.0;
    if (still_s >= 2.0) break;
    prob.ref.clear();
    for (int k = 0; k < o.horizon; ++k)
      prob.ref.push_back(path[std::min(path.size() - 1, nearest + static_cast<std::size_t>(k))]);
    prob.state = {x, y, th};
    double sp = 0.0;
    attitude(x, y, th, prob.cp, prob.cr, sp);
    for (unsigned i = 0; i < n; ++i) u[i] = std::clamp(u[i], lo[i], hi[i]);  // warm start
    double f = 0.0;
    try {
      opt.optimize(u, f);
    } catch (const std::exception&) {
      // A failed line search leaves u at the best point found: apply it, as an NMPC would.
    }
    advance(u[0], u[1], o.replan_s);
  }
  r.evaluations = prob.evaluations;
  r.goal_distance_m = (Eigen::Vector2d(x, y) - goal).norm();
  // Stop: speed to 0 through the drive, steering held.
  for (int s = 0; s < 1000 && std::abs(v) > 1e-9; ++s) advance(0.0, delta, o.dt);
  return r;
}

}  // namespace uneven::backend
