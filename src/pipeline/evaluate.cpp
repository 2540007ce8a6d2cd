#include "uneven/pipeline/evaluate.hpp"

#include <algorithm>
#include <chrono>

#include "uneven/backend/assess.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"
#include "uneven/tracking/reference.hpp"

namespace uneven::pipeline {

std::uint64_t pair_seed(const config::Config& config, int pair_id) {
  return pair_stream_seed(config.frontend.seed, pair_id);
}

namespace {

/// Kinematics every `dt` seconds from samples every backend::kDenseStep_s, linearly
/// interpolated (a method without polynomials, tracked at another control period).
std::vector<KinematicSample> resample_linear(const std::vector<KinematicSample>& k, double dt) {
  std::vector<KinematicSample> out;
  if (k.empty()) return out;
  const double end = k.back().t;
  std::size_t j = 0;
  for (long long i = 0;; ++i) {
    const double t = std::min(end, k.front().t + static_cast<double>(i) * dt);
    while (j + 1 < k.size() && k[j + 1].t < t) ++j;
    const KinematicSample& a = k[j];
    const KinematicSample& b = k[std::min(j + 1, k.size() - 1)];
    const double w = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
    auto mix = [w](double u, double v) { return u + w * (v - u); };
    out.push_back({t, mix(a.x, b.x), mix(a.y, b.y), mix(a.yaw, b.yaw), mix(a.vx, b.vx),
                   mix(a.vy, b.vy), mix(a.ax, b.ax), mix(a.ay, b.ay), mix(a.yaw_rate, b.yaw_rate)});
    if (t >= end) break;
  }
  return out;
}

}  // namespace

PairOutcome evaluate_pair(const World& world, const config::Config& config,
                          const methods::Method& method, const PosePair& pair,
                          const PairOptions& options) {
  PairOutcome out;
  const CpuBudget pair_budget(options.deadline_s);  // the pair's safety net, in CPU time
  metrics::PairRecord& r = out.record;
  r.variant = options.variant;
  r.method = method.name();
  r.pair = pair;
  methods::MethodResult plan =
      method.plan(world.frame().to_local(pair), pair_seed(config, pair.id));
  r.status = plan.status;
  r.message = plan.message;
  // The front end names the endpoint without coordinates (it plans in the local frame): the
  // user reads the pose in the cloud's frame.
  const bool start_bad = r.status == PlanStatus::kInvalidStart;
  const std::string endpoint = start_bad ? "start" : "goal";
  if ((start_bad || r.status == PlanStatus::kInvalidGoal) &&
      r.message.rfind(endpoint + " ", 0) == 0) {
    const Pose2& p = start_bad ? pair.start : pair.goal;
    r.message.insert(endpoint.size(), printf_text(" (%.3f, %.3f, %.3f)", p.x, p.y, p.yaw));
  }
  r.planned = true;
  r.front_end_ms = plan.front_end_ms;
  r.back_end_ms = plan.back_end_ms;
  r.plan_ms = plan.plan_ms;
  if (options.keep_outputs) out.path = plan.path;
  r.solver_result = plan.solver_result;
  if (options.keep_outputs) out.solver_trace = plan.solver_trace;
  out.line_search_retries = plan.line_search_retries;
  if (plan.untimed) {  // a path without timing: its curvature, nothing to track
    r.has_path_curvature = true;
    r.length_m = plan.untimed->length_m;
    r.kappa_mean = plan.untimed->kappa_mean;
    r.kappa_max = plan.untimed->kappa_max;
    r.max_rel_violation = plan.untimed->violation;
    r.cost_initial = plan.cost_initial;
    r.cost_final = plan.cost_final;
  }
  if (!plan.has_trajectory) return out;

  metrics::set_assessment(r, plan.assessment);
  r.outer_iterations = plan.outer_iterations;
  r.solver_evaluations = plan.evaluations;
  r.cost_initial = plan.cost_initial;
  r.cost_final = plan.cost_final;
  if (options.keep_outputs) {
    out.trajectory = plan.trajectory;
    out.dense = plan.dense;
  }

  const auto t0 = std::chrono::steady_clock::now();
  // The reference from the dense check's samples when the simulator runs at their spacing.
  std::vector<KinematicSample> resampled;
  if (config.tracking.sim_dt_s != backend::kDenseStep_s)
    resampled = plan.trajectory ? sample_kinematics(*plan.trajectory, config.tracking.sim_dt_s)
                                : resample_linear(plan.kinematics, config.tracking.sim_dt_s);
  const tracking::Reference ref(resampled.empty() ? plan.kinematics : resampled,
                                config.vehicle.wheelbase_m, config.vehicle.max_steer_rad);
  const double left_s = std::max(0.0, pair_budget.left_s());
  out.tracking = tracking::track(ref, world.ground(), config::tracking_options(config),
                                 pair_stream_seed(config.tracking.seed, pair.id),
                                 options.keep_outputs, left_s);
  const tracking::TrackingResult& tr = out.tracking;
  r.track_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (tr.status == PlanStatus::kTimeout) {
    r.status = PlanStatus::kTimeout;
    r.message = tr.message;
  } else {
    metrics::set_tracking(r, tr);
    if (tr.status == PlanStatus::kTrackingDiverged && r.status == PlanStatus::kOk) {
      r.status = PlanStatus::kTrackingDiverged;
      r.message = tr.message;
    }
  }
  return out;
}

TrajectoryOutcome evaluate_trajectory(const World& world, const config::Config& config,
                                      const std::vector<TimedPose>& poses,
                                      const std::string& source) {
  const TerrainFrame& frame = world.frame();
  const TimedPose& s0 = poses.front();
  if (!frame.contains_world(s0.x, s0.y))
    throw InputError(source + ": the first sample " + world.outside_map(s0.x, s0.y));
  // The trajectory is in the cloud's frame; differences are taken in the local one.
  std::vector<TimedPose> local = poses;
  for (TimedPose& p : local) {
    p.x -= frame.origin[0];
    p.y -= frame.origin[1];
  }
  TrajectoryOutcome out;
  const std::vector<KinematicSample> kin = kinematics_from_poses(local);
  out.assessment = backend::assess(kin, world.map(), config::back_end_options(config));
  const tracking::Reference ref(kin, config.vehicle.wheelbase_m, config.vehicle.max_steer_rad);
  out.tracking = tracking::track(ref, world.ground(), config::tracking_options(config),
                                 config.tracking.seed, true, config.bench.pair_timeout_s);
  metrics::PairRecord& r = out.record;
  r.variant = "track";
  r.pair.start = {poses.front().x, poses.front().y, poses.front().yaw};
  r.pair.goal = {poses.back().x, poses.back().y, poses.back().yaw};
  r.status = out.tracking.status;
  r.message = out.tracking.message;
  metrics::set_assessment(r, out.assessment);
  metrics::set_tracking(r, out.tracking);
  return out;
}

}  // namespace uneven::pipeline
