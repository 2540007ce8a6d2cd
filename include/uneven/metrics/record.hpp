#pragma once
/// One benchmark row: a pair through front end, back end and tracking (CONTRACT.md sections 7
/// and 8), the CSV form of `runs.csv`, and the per-pair output files.
#include <optional>
#include <string>
#include <vector>

#include "uneven/backend/assess.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/frame.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/status.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/tracking/simulator.hpp"
#include "uneven/tracking/track.hpp"

namespace uneven::metrics {

struct PairRecord {
  std::string variant;
  std::string method;  ///< the planning method (config key `method`)
  PosePair pair;
  PlanStatus status = PlanStatus::kError;
  std::string message;
  double front_end_ms = 0.0, back_end_ms = 0.0, plan_ms = 0.0, track_ms = 0.0;
  bool planned = false;  ///< reached the planner (timings apply)
  bool has_trajectory = false;
  /// An untimed output: only length_m, kappa_mean, kappa_max and max_rel_violation (the path's
  /// curvature against the vehicle's) apply.
  bool has_path_curvature = false;
  double length_m = 0, duration_s = 0, kappa_mean = 0, kappa_max = 0, max_vx = 0, max_ax = 0,
         max_ay = 0, min_cos_xi = 1, max_sigma = 0, max_rel_violation = 0, nonholonomic_max_mps = 0;
  int outer_iterations = 0,
      solver_evaluations = 0;  ///< back end: PHR outer iterations, evaluations
  std::string solver_result;   ///< NLopt's outcome of the back end's last solve (empty: not run)
  /// The back end's objective (weighted jerk + roughness + time) at its initial guess and at the
  /// returned trajectory.
  double cost_initial = 0, cost_final = 0;
  bool tracked = false;
  double tracking_error_mean_m = 0, tracking_error_max_m = 0, tracking_error_rmse_m = 0,
         cross_track_mean_m = 0, final_position_error_m = 0, final_yaw_error_rad = 0,
         mpc_ms_mean = 0;
  /// The bullet plant's wheel-steps without ground contact and at the friction limit, as shares
  /// of all wheel-steps (negative: the kinematic plant, which has neither; written empty).
  double wheels_airborne_share = -1, wheels_sliding_share = -1;
};

/// Fills the trajectory columns of `r` from a dense assessment (and sets has_trajectory).
void set_assessment(PairRecord& r, const backend::Assessment& a);
/// Fills the tracking columns of `r` (and sets tracked) unless the run timed out.
void set_tracking(PairRecord& r, const tracking::TrackingResult& t);

/// A trajectory's dense samples (local frame; BackendResult::dense, every 0.01 s) as
/// `t,x,y,z,yaw,vx,ax,ay,kappa,cos_xi,sigma` in the cloud's frame, the format `uneven track`
/// reads (times strictly increasing).
std::string trajectory_csv(const std::vector<backend::DenseSample>& dense,
                           const TerrainFrame& frame);

/// A tracking run's log (local frame) as `t,x,y,z,yaw,v,steer,ref_x,ref_y,error` in the cloud's
/// frame (one row per control period).
std::string tracking_csv(const tracking::TrackingResult& result, const TerrainFrame& frame);

/// A path (local frame) as `x,y,yaw` in the cloud's frame.
std::string path_csv(const Path& path, const TerrainFrame& frame);

/// The columns of runs.csv, in order.
const std::vector<std::string>& record_columns();
/// One CSV line (with the newline); fields that do not apply are empty, never NaN.
std::string to_csv_row(const PairRecord& r);

/// Rows read back from a runs.csv: header plus string fields, for summaries, merge and resume.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  ///< -1 when absent
};
/// Strict reader of unquoted CSV: a missing file is empty; a row whose field count differs is an
/// InputError naming the file and line, except an unterminated last line (a write cut by a kill),
/// which is dropped and reported through `dropped_partial`.
CsvTable read_csv(const std::string& path, bool* dropped_partial = nullptr);
/// Free text made safe for an unquoted CSV field (commas become ';', line breaks spaces).
std::string csv_text(const std::string& s);

}  // namespace uneven::metrics
