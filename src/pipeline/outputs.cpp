#include "uneven/pipeline/outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "uneven/config/loader.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/text.hpp"
#include "uneven/metrics/record.hpp"
#include "uneven/tracking/reference.hpp"

namespace uneven::pipeline {
namespace {

void make_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError(dir + ": cannot create the output folder: " + ec.message());
}

void write_metrics(const std::string& path, const metrics::PairRecord& r) {
  std::string header;
  for (const auto& c : metrics::record_columns()) header += (header.empty() ? "" : ",") + c;
  write_text_file(path, header + "\n" + metrics::to_csv_row(r));
}

void describe_tracking(const tracking::TrackingResult& tr, std::vector<std::string>& lines) {
  lines.push_back(printf_text(
      "tracking     %s: error mean %.4f m, rmse %.4f m, max %.4f m, cross-track %.4f m, final "
      "%.4f m / %.3f rad",
      status_name(tr.status), tr.error_mean_m, tr.error_rmse_m, tr.error_max_m,
      tr.cross_track_mean_m, tr.final_position_error_m, tr.final_yaw_error_rad));
  lines.push_back(printf_text(
      "simulated    %.2f s in %.3f s wall (%.0fx real time), MPC %.3f ms mean / %.3f ms max per "
      "period, constrained %ld, fallbacks %ld",
      tr.simulated_s, tr.wall_s, tr.wall_s > 0 ? tr.simulated_s / tr.wall_s : 0.0, tr.mpc_ms_mean,
      tr.mpc_ms_max, tr.mpc_constrained, tr.mpc_failures));
  if (tr.plant == config::PlantKind::kBullet) {
    const double wheel_steps = 4.0 * std::max(1L, tr.physics_steps);
    lines.push_back(
        printf_text("plant        bullet: %ld physics steps, wheels airborne %.2f %%, "
                    "sliding %.2f %%",
                    tr.physics_steps, 100.0 * tr.wheel_steps_airborne / wheel_steps,
                    100.0 * tr.wheel_steps_sliding / wheel_steps));
  }
  if (tr.unknown_contacts > 0)
    log::warn(std::to_string(tr.unknown_contacts) +
              " contact evaluations found too few points (flat ground assumed)");
}

}  // namespace

PosePair choose_pair(const config::Scenario& sc, const World& world,
                     const std::optional<PosePair>& explicit_pair, int pair_id) {
  if (explicit_pair) {
    for (const auto& [name, p] : {std::pair<const char*, Pose2>{"--start", explicit_pair->start},
                                  {"--goal", explicit_pair->goal}})
      if (!world.frame().contains_world(p.x, p.y))
        throw InputError(std::string("uneven plan: ") + name + " " + world.outside_map(p.x, p.y));
    return *explicit_pair;
  }
  if (sc.pairs.kind == config::PairSource::Kind::kNone)
    throw InputError(sc.path + ": the scenario has no pairs; give --start and --goal");
  const std::vector<PosePair> pairs = scenario_pairs(sc, world);
  const int want = pair_id >= 0 ? pair_id : 0;
  const auto it =
      std::find_if(pairs.begin(), pairs.end(), [want](const PosePair& p) { return p.id == want; });
  if (it == pairs.end())
    throw InputError("uneven plan: --pair " + std::to_string(want) +
                     ": the scenario has pairs 0.." + std::to_string(pairs.back().id));
  return *it;
}

void write_plan_folder(const std::string& dir, const config::Config& config, const World& world,
                       const PairOutcome& outcome) {
  make_folder(dir);
  write_text_file(dir + "/config.yaml", config::to_yaml(config));
  const TerrainFrame& frame = world.frame();
  if (!outcome.path.empty())
    write_text_file(dir + "/path.csv", metrics::path_csv(outcome.path, frame));
  if (!outcome.dense.empty())
    write_text_file(dir + "/trajectory.csv", metrics::trajectory_csv(outcome.dense, frame));
  if (outcome.record.tracked)
    write_text_file(dir + "/tracking.csv", metrics::tracking_csv(outcome.tracking, frame));
  write_metrics(dir + "/metrics.csv", outcome.record);
}

void write_track_folder(const std::string& dir, const config::Config& config, const World& world,
                        const TrajectoryOutcome& outcome) {
  make_folder(dir);
  write_text_file(dir + "/config.yaml", config::to_yaml(config));
  write_text_file(dir + "/tracking.csv", metrics::tracking_csv(outcome.tracking, world.frame()));
  write_metrics(dir + "/metrics.csv", outcome.record);
}

std::vector<std::string> describe_plan(const PairOutcome& outcome, const config::Config& config) {
  const metrics::PairRecord& r = outcome.record;
  std::vector<std::string> lines;
  const auto& p = r.pair;
  lines.push_back(printf_text("pair         %d: (%.3f, %.3f, %.3f) -> (%.3f, %.3f, %.3f)", p.id,
                              p.start.x, p.start.y, p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw));
  lines.push_back(printf_text("method       %s", r.method.c_str()));
  lines.push_back(printf_text("status       %s: %s", status_name(r.status), r.message.c_str()));
  lines.push_back(printf_text("time         front end %.1f ms, back end %.1f ms, total %.1f ms",
                              r.front_end_ms, r.back_end_ms, r.plan_ms));
  if (!r.solver_result.empty()) {
    std::string trace;
    for (const auto& it : outcome.solver_trace)
      trace += printf_text("%s%.2g", trace.empty() ? "" : " ", it.residual);
    const std::string retries =
        outcome.line_search_retries > 0
            ? printf_text(" (%d inner solve%s re-run after a failed line search)",
                          outcome.line_search_retries, outcome.line_search_retries == 1 ? "" : "s")
            : "";
    lines.push_back(
        printf_text("solver       %s: %d outer iteration%s%s, %d evaluations, NLopt %s%s%s",
                    config.method != config::MethodKind::kProposed         ? "penalty L-BFGS"
                    : config.backend.driver == config::BackendDriver::kPhr ? "PHR"
                                                                           : "AUGLAG",
                    r.outer_iterations, r.outer_iterations == 1 ? "" : "s", retries.c_str(),
                    r.solver_evaluations, r.solver_result.c_str(),
                    trace.empty() ? "" : "; residual per outer iteration ", trace.c_str()));
    if (r.has_trajectory)
      lines.push_back(printf_text("cost         %.4g at the initial guess, %.4g returned (%s)",
                                  r.cost_initial, r.cost_final,
                                  config.method == config::MethodKind::kProposed
                                      ? "weighted jerk + roughness + time"
                                      : "jerk + time + penalties"));
  }
  if (!outcome.path.empty()) {
    const auto stretches = split_at_cusps(outcome.path);
    const long reverse = std::count_if(stretches.begin(), stretches.end(),
                                       [](const PathSegment& s) { return s.direction < 0; });
    lines.push_back(printf_text("path         %.2f m, %zu stretch%s (%ld reversing, %zu cusp%s)",
                                path_length(outcome.path), stretches.size(),
                                stretches.size() == 1 ? "" : "es", reverse, stretches.size() - 1,
                                stretches.size() == 2 ? "" : "s"));
  }
  if (r.has_trajectory)
    lines.push_back(
        printf_text("trajectory   %.2f m in %.2f s, max v_x %.3f m/s, mean |kappa| %.3f 1/m, "
                    "worst violation %.4f",
                    r.length_m, r.duration_s, r.max_vx, r.kappa_mean, r.max_rel_violation));
  if (r.tracked) describe_tracking(outcome.tracking, lines);
  return lines;
}

std::vector<std::string> describe_track(const TrajectoryOutcome& outcome, const std::string& source,
                                        std::size_t samples) {
  const backend::Assessment& a = outcome.assessment;
  std::vector<std::string> lines;
  lines.push_back(printf_text(
      "trajectory   %s: %zu samples, %.2f m in %.2f s, max v_x %.3f m/s, mean |kappa| %.3f 1/m",
      source.c_str(), samples, a.length_m, a.duration_s, a.max_vx, a.kappa_mean));
  lines.push_back(printf_text("limits       worst relative violation %.4f (%s)",
                              a.max_rel_violation(), a.violated().c_str()));
  describe_tracking(outcome.tracking, lines);
  return lines;
}

TrajectoryOutcome evaluate_trajectory_file(const World& world, const config::Config& config,
                                           const std::string& path, std::size_t* samples) {
  const std::vector<TimedPose> poses = tracking::read_trajectory_csv(path);
  if (samples) *samples = poses.size();
  return evaluate_trajectory(world, config, poses, path);
}

}  // namespace uneven::pipeline
