#include "uneven/methods/wang.hpp"

#include <chrono>
#include <cmath>

#include "uneven/backend/penalty_minco.hpp"
#include "uneven/frontend/surface_astar.hpp"
#include "uneven/mapping/surface.hpp"

namespace uneven::methods {

namespace {

mapping::SurfaceOptions surface_options(const config::Config& c) {
  const config::WangConfig& w = c.methods.wang;
  mapping::SurfaceOptions o;
  o.unknown = c.mapping.unknown_policy;
  o.cell_m = w.grid_m;
  o.voxel_m = w.voxel_m;
  o.cost_scale = w.cost_scale;
  o.cost_floor = w.cost_floor;
  o.cost_cap = w.cost_cap;
  o.field_radius_m = w.field_radius_m;
  o.clearance_m = w.clearance_m;
  return o;
}

/// Points every `piece_length` of arc length along a polyline, its ends included (N + 1 points,
/// N = the length over piece_length rounded up).
std::vector<Eigen::Vector3d> waypoints_along(const std::vector<Eigen::Vector3d>& line,
                                             double piece_length) {
  return resample_evenly(
      line, piece_length,
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (b - a).norm(); },
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w) {
        return Eigen::Vector3d(a + w * (b - a));
      });
}

class WangMethod final : public Method {
 public:
  WangMethod(const config::Config& config, const mapping::TerrainMap& map)
      : map_(map),
        config_(config.methods.wang),
        back_end_(config::back_end_options(config)),
        surface_(map, surface_options(config)) {
    astar_.heuristic_factor = config_.heuristic_factor;
    astar_.field_bias = config_.astar_field_bias;
    astar_.height_bias = config_.astar_height_bias;
    astar_.max_expansions = config_.astar_max_expansions;
    minco_.samples_per_piece = config_.samples_per_piece;
    minco_.clearance_m = config_.clearance_m;
    minco_.rho_time = config_.rho_time;
    minco_.rho_obstacle = config_.rho_obstacle;
    minco_.rho_velocity = config_.rho_velocity;
    minco_.rho_acceleration = config_.rho_acceleration;
    minco_.v_max = config.limits.v_max_mps;
    minco_.a_max = config.limits.a_lon_mps2;
    minco_.max_evaluations = config_.max_evaluations;
    minco_.ftol_rel = config_.ftol_rel;
    minco_.time_limit_s = config.backend.time_limit_s;
  }

  MethodResult plan(const PosePair& pair, std::uint64_t /*seed: deterministic*/) const override {
    MethodResult r;
    const Stopwatch clock;
    const frontend::SurfaceAStarResult search = frontend::surface_astar(
        surface_, pair.start.x, pair.start.y, pair.goal.x, pair.goal.y, astar_);
    r.front_end_ms = r.plan_ms = clock.ms();
    if (search.status != PlanStatus::kOk) {
      r.status = search.status;
      r.message = search.message;
      return r;
    }
    // The search's cell centres, from exactly the start to exactly the goal.
    std::vector<Eigen::Vector3d> line = search.points;
    line.front().head<2>() << pair.start.x, pair.start.y;
    line.back().head<2>() << pair.goal.x, pair.goal.y;
    r.path = path_through(line, pair);

    std::vector<Eigen::Vector3d> points = waypoints_along(line, config_.piece_length_m);
    for (Eigen::Vector3d& p : points) {  // lifted above the surface, as theirs
      const double h = surface_.height_at(p.x(), p.y());
      p.z() = (std::isfinite(h) ? h : p.z()) + config_.lift_m;
    }
    double length = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
    const int pieces = static_cast<int>(points.size()) - 1;
    const double v_max = minco_.v_max;
    // T0 = L / (N v_max) per piece; the boundary speed along the start and goal headings, as the
    // proposed method's (a car starts and ends along its heading).
    const double piece_time = std::max(1e-3, length / (pieces * v_max));
    const double vb = back_end_.backend.boundary_speed_mps;
    const Eigen::Vector3d v0(vb * std::cos(pair.start.yaw), vb * std::sin(pair.start.yaw), 0.0);
    const Eigen::Vector3d v1(vb * std::cos(pair.goal.yaw), vb * std::sin(pair.goal.yaw), 0.0);
    const backend::PenaltyMincoResult opt =
        backend::optimize_penalty_minco(surface_, minco_, points, v0, v1, piece_time);
    r.solver_result = opt.solver_result;
    r.evaluations = opt.evaluations;
    r.outer_iterations = 1;
    r.cost_initial = opt.cost_initial;
    r.cost_final = opt.cost_final;
    r.plan_ms = clock.ms();
    r.back_end_ms = r.plan_ms - r.front_end_ms;
    if (!opt.ok) {
      r.status = PlanStatus::kError;
      r.message = opt.message;
      return r;
    }
    r.kinematics = kinematics_along_velocity(opt.trajectory, backend::kDenseStep_s, pair.start.yaw);
    r.plan_ms = clock.ms();
    r.back_end_ms = r.plan_ms - r.front_end_ms;
    assess_output(r, map_, back_end_);  // the pipeline's dense check, not part of t_p
    return r;
  }
  const char* name() const override { return "wang"; }

 private:
  const mapping::TerrainMap& map_;
  config::WangConfig config_;
  config::BackEndOptions back_end_;
  mapping::SurfaceGrid surface_;  // built once per map (map building, not planning time)
  frontend::SurfaceAStarOptions astar_;
  backend::PenaltyMincoOptions minco_;
};

}  // namespace

std::unique_ptr<Method> make_wang(const config::Config& config, const mapping::TerrainMap& map) {
  return std::make_unique<WangMethod>(config, map);
}

}  // namespace uneven::methods
