#include "uneven/metrics/record.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>

#include "uneven/backend/assess.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/core/text.hpp"

namespace uneven::metrics {

void set_assessment(PairRecord& r, const backend::Assessment& a) {
  r.has_trajectory = true;
  r.length_m = a.length_m;
  r.duration_s = a.duration_s;
  r.kappa_mean = a.kappa_mean;
  r.kappa_max = a.kappa_max;
  r.max_vx = a.max_vx;
  r.max_ax = a.max_ax;
  r.max_ay = a.max_ay;
  r.min_cos_xi = a.min_cos_xi;
  r.max_sigma = a.max_sigma;
  r.max_rel_violation = a.max_rel_violation();
  r.nonholonomic_max_mps = a.nonholonomic_max_mps;
}

void set_tracking(PairRecord& r, const tracking::TrackingResult& t) {
  r.track_ms = t.wall_s * 1000.0;
  if (t.status == PlanStatus::kTimeout) return;
  r.tracked = true;
  r.tracking_error_mean_m = t.error_mean_m;
  r.tracking_error_max_m = t.error_max_m;
  r.tracking_error_rmse_m = t.error_rmse_m;
  r.cross_track_mean_m = t.cross_track_mean_m;
  r.final_position_error_m = t.final_position_error_m;
  r.final_yaw_error_rad = t.final_yaw_error_rad;
  r.mpc_ms_mean = t.mpc_ms_mean;
  if (t.plant == config::PlantKind::kBullet && t.physics_steps > 0) {
    const double wheel_steps = 4.0 * static_cast<double>(t.physics_steps);
    r.wheels_airborne_share = static_cast<double>(t.wheel_steps_airborne) / wheel_steps;
    r.wheels_sliding_share = static_cast<double>(t.wheel_steps_sliding) / wheel_steps;
  }
}

std::string trajectory_csv(const std::vector<backend::DenseSample>& dense,
                           const TerrainFrame& frame) {
  std::string text = "t,x,y,z,yaw,vx,ax,ay,kappa,cos_xi,sigma\n";
  char buf[256], last_t[32] = "";
  for (const auto& d : dense) {
    char t[32];
    std::snprintf(t, sizeof t, "%.6f", d.t);
    if (std::strcmp(t, last_t) == 0)
      continue;  // the end sample can fall within 1e-6 s of the last tick
    std::memcpy(last_t, t, sizeof t);
    std::snprintf(buf, sizeof buf, "%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t,
                  frame.world_x(d.x), frame.world_y(d.y), frame.world_z(d.z), d.yaw, d.vx, d.ax,
                  d.ay, d.kappa, d.cos_xi, d.sigma);
    text += buf;
  }
  return text;
}

std::string path_csv(const Path& path, const TerrainFrame& frame) {
  std::string text = "x,y,yaw\n";
  char buf[128];
  for (const auto& p : path) {
    std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f\n", frame.world_x(p.x), frame.world_y(p.y),
                  p.yaw);
    text += buf;
  }
  return text;
}

std::string tracking_csv(const tracking::TrackingResult& tr, const TerrainFrame& frame) {
  std::string text = "t,x,y,z,yaw,v,steer,ref_x,ref_y,error\n";
  char buf[256];
  for (const auto& s : tr.log) {
    std::snprintf(buf, sizeof buf, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t,
                  frame.world_x(s.x), frame.world_y(s.y), frame.world_z(s.z), s.yaw, s.v, s.steer,
                  frame.world_x(s.ref_x), frame.world_y(s.ref_y), s.error);
    text += buf;
  }
  return text;
}

const std::vector<std::string>& record_columns() {
  static const std::vector<std::string> kColumns = {"variant",
                                                    "method",
                                                    "pair_id",
                                                    "sx",
                                                    "sy",
                                                    "syaw",
                                                    "gx",
                                                    "gy",
                                                    "gyaw",
                                                    "status",
                                                    "front_end_ms",
                                                    "back_end_ms",
                                                    "plan_ms",
                                                    "track_ms",
                                                    "length_m",
                                                    "duration_s",
                                                    "kappa_mean",
                                                    "kappa_max",
                                                    "max_vx",
                                                    "max_ax",
                                                    "max_ay",
                                                    "min_cos_xi",
                                                    "max_sigma",
                                                    "max_rel_violation",
                                                    "nonholonomic_max_mps",
                                                    "tracking_error_mean_m",
                                                    "tracking_error_max_m",
                                                    "tracking_error_rmse_m",
                                                    "cross_track_mean_m",
                                                    "final_position_error_m",
                                                    "final_yaw_error_rad",
                                                    "mpc_ms_mean",
                                                    "wheels_airborne_share",
                                                    "wheels_sliding_share",
                                                    "outer_iterations",
                                                    "solver_evaluations",
                                                    "solver_result",
                                                    "cost_initial",
                                                    "cost_final",
                                                    "message"};
  return kColumns;
}

std::string csv_text(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    if (ch == ',')
      ch = ';';
    else if (ch == '"')
      ch = '\'';
    else if (ch == '\n' || ch == '\r')
      ch = ' ';
  }
  return out;
}

namespace {

std::string num(double v, const char* fmt = "%.6g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::string to_csv_row(const PairRecord& r) {
  const auto& p = r.pair;
  std::string s = csv_text(r.variant) + "," + csv_text(r.method) + "," + std::to_string(p.id);
  for (double v : {p.start.x, p.start.y, p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw})
    s += "," + num(v, "%.6f");
  s += std::string(",") + status_name(r.status);
  for (double v : {r.front_end_ms, r.back_end_ms, r.plan_ms})
    s += "," + (r.planned ? num(v, "%.3f") : std::string());
  s += "," + (r.tracked ? num(r.track_ms, "%.3f") : std::string());
  // An untimed output fills the columns a path has (length, curvature and its violation).
  const bool path_only = !r.has_trajectory && r.has_path_curvature;
  const double* path_columns[] = {&r.length_m, &r.kappa_mean, &r.kappa_max, &r.max_rel_violation};
  for (const double* v :
       {&r.length_m, &r.duration_s, &r.kappa_mean, &r.kappa_max, &r.max_vx, &r.max_ax, &r.max_ay,
        &r.min_cos_xi, &r.max_sigma, &r.max_rel_violation, &r.nonholonomic_max_mps}) {
    const bool applies = r.has_trajectory ||
                         (path_only && std::find(std::begin(path_columns), std::end(path_columns),
                                                 v) != std::end(path_columns));
    s += "," + (applies ? num(*v) : std::string());
  }
  for (double v : {r.tracking_error_mean_m, r.tracking_error_max_m, r.tracking_error_rmse_m,
                   r.cross_track_mean_m, r.final_position_error_m, r.final_yaw_error_rad})
    s += "," + (r.tracked ? num(v) : std::string());
  s += "," + (r.tracked ? num(r.mpc_ms_mean, "%.4f") : std::string());
  for (double v : {r.wheels_airborne_share, r.wheels_sliding_share})
    s += "," + (r.tracked && v >= 0 ? num(v, "%.4f") : std::string());
  s += "," + (r.has_trajectory ? std::to_string(r.outer_iterations) : std::string());
  s += "," + (r.has_trajectory ? std::to_string(r.solver_evaluations) : std::string());
  s += "," + csv_text(r.solver_result);
  for (double v : {r.cost_initial, r.cost_final})
    s += "," + (r.has_trajectory ? num(v) : std::string());
  s += "," + csv_text(r.message) + "\n";
  return s;
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable read_csv(const std::string& path, bool* dropped_partial) {
  CsvTable t;
  if (dropped_partial) *dropped_partial = false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return t;
  std::fclose(f);
  std::string text = read_file(path);
  if (!text.empty() && text.back() != '\n') {
    // The last write was cut (kill during a write): its row is incomplete.
    text.erase(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
    if (dropped_partial) *dropped_partial = true;
  }
  const auto lines = split(text, '\n');
  std::size_t li = 0;
  for (; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    if (t.header.empty()) {
      for (const auto& h : split(trim(lines[li]), ',')) t.header.push_back(trim(h));
      continue;
    }
    std::string line = lines[li];
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto cells = split(line, ',');
    if (cells.size() != t.header.size())
      throw InputError(path + ":" + std::to_string(li + 1) + ": expected " +
                       std::to_string(t.header.size()) + " fields, got " +
                       std::to_string(cells.size()));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace uneven::metrics
