#include "uneven/methods/putn.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "uneven/backend/gpr.hpp"
#include "uneven/backend/nmpc_rollout.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/frontend/pf_rrt_star.hpp"
#include "uneven/mapping/voxel_surface.hpp"

namespace uneven::methods {
namespace {

/// A polyline resampled every `spacing` (its ends kept), in the plane.
std::vector<Eigen::Vector2d> resample_xy(const std::vector<Eigen::Vector3d>& line, double spacing) {
  std::vector<Eigen::Vector2d> out{line.front().head<2>()};
  double carry = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d a = line[i - 1].head<2>(), b = line[i].head<2>();
    const double len = (b - a).norm();
    double s = spacing - carry;
    while (s <= len) {
      out.push_back(a + (b - a) * (s / len));
      s += spacing;
    }
    carry = len - (s - spacing);
  }
  if ((out.back() - line.back().head<2>()).norm() > 1e-9) out.push_back(line.back().head<2>());
  return out;
}

/// The cloud, and where the map's unknown ground counts as free (mapping.unknown_policy free:
/// the reference profile), a point at the map's stored height in every map cell without one, so
/// that PUTN drives on the ground the other methods and the dense check see.
std::vector<Point3> with_free_unknown(const std::vector<Point3>& points,
                                      const mapping::TerrainMap& map,
                                      config::UnknownPolicy unknown) {
  std::vector<Point3> out = points;
  if (unknown != config::UnknownPolicy::kFree) return out;
  const mapping::GridSpec& s = map.spec();
  std::vector<unsigned char> has(static_cast<std::size_t>(s.nx) * s.ny, 0);
  for (const Point3& p : points) {
    const int i = static_cast<int>(std::floor((p.x - s.x_min) / s.xy_resolution));
    const int j = static_cast<int>(std::floor((p.y - s.y_min) / s.xy_resolution));
    if (i >= 0 && j >= 0 && i < s.nx && j < s.ny) has[static_cast<std::size_t>(i) * s.ny + j] = 1;
  }
  for (int i = 0; i < s.nx; ++i)
    for (int j = 0; j < s.ny; ++j)
      if (!has[static_cast<std::size_t>(i) * s.ny + j])
        out.push_back({static_cast<float>(s.x_center(i)), static_cast<float>(s.y_center(j)),
                       map.cell(i, j, 0).z});
  return out;
}

class PutnMethod final : public Method {
 public:
  PutnMethod(const config::Config& config, const mapping::TerrainMap& map,
             const mapping::PointIndex& cloud)
      : map_(map),
        config_(config.methods.putn),
        back_end_(config::back_end_options(config)),
        grid_(with_free_unknown(cloud.points(), map, config.mapping.unknown_policy),
              config.methods.putn.voxel_m) {
    const config::PutnConfig& p = config_;
    search_.plane = {p.radius_fit_plane_m, p.w_fit_plane, p.w_flatness, p.w_slope,
                     p.w_sparsity,         p.ratio_min,   p.ratio_max,  p.conv_thre};
    search_.step_size_m = p.step_size_m;
    search_.h_surf_m = p.h_surf_car_m;
    search_.neighbor_radius_m = p.neighbor_radius_m;
    search_.goal_bias = p.goal_bias;
    search_.goal_threshold_m = p.goal_threshold_m;
    search_.iterations_per_call = p.iterations_per_call;
    search_.max_calls = p.max_calls;
    const mapping::GridSpec& s = map.spec();
    search_.x_min = s.x_min;
    search_.x_max = s.x_max();
    search_.y_min = s.y_min;
    search_.y_max = s.y_max();
    mpc_.horizon = p.mpc_horizon;
    mpc_.step_s = p.mpc_step_s;
    mpc_.q_x = p.mpc_q[0];
    mpc_.q_y = p.mpc_q[1];
    mpc_.q_yaw = p.mpc_q[2];
    mpc_.r_v = p.mpc_r[0];
    mpc_.r_delta = p.mpc_r[1];
    mpc_.max_evaluations = p.mpc_max_evaluations;
    mpc_.replan_s = p.mpc_replan_s;
    mpc_.v_max = config.limits.v_max_mps;
    mpc_.delta_max = config.vehicle.max_steer_rad;
    mpc_.wheelbase = config.vehicle.wheelbase_m;
    mpc_.accel = config.limits.a_lon_mps2;
    mpc_.steer_rate = config.vehicle.max_steer_rate_radps;
  }
  const char* name() const override { return "putn"; }

  MethodResult plan(const PosePair& pair, std::uint64_t seed) const override {
    MethodResult r;
    const Stopwatch clock;
    const frontend::PfRrtStarResult search = frontend::pf_rrt_star(
        grid_, {pair.start.x, pair.start.y}, {pair.goal.x, pair.goal.y}, search_, seed);
    r.front_end_ms = r.plan_ms = clock.ms();
    if (search.status != PlanStatus::kOk) {
      r.status = search.status;
      r.message = search.message;
      return r;
    }
    std::vector<Eigen::Vector3d> line = search.path;
    line.front().head<2>() << pair.start.x, pair.start.y;
    line.back().head<2>() << pair.goal.x, pair.goal.y;
    // Their path is published every 0.1 m = v_max T: the NMPC's reference (the next N points)
    // moves at v_max.
    const std::vector<Eigen::Vector2d> path = resample_xy(line, mpc_.v_max * mpc_.step_s);
    std::vector<Eigen::Vector3d> flat;
    for (const auto& p : path) flat.emplace_back(p.x(), p.y(), 0.0);
    r.path = path_through(flat, pair);

    // The GPR of tau along the path, trained on the tree nodes nearest to it.
    std::vector<std::pair<double, std::size_t>> by_distance;
    for (std::size_t i = 0; i < search.node_positions.size(); ++i) {
      double d = 1e300;
      for (const auto& p : line) d = std::min(d, (search.node_positions[i] - p).squaredNorm());
      by_distance.emplace_back(d, i);
    }
    const std::size_t keep =
        std::min<std::size_t>(by_distance.size(), static_cast<std::size_t>(config_.gpr_max_points));
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<long>(keep),
                      by_distance.end());
    std::vector<Eigen::Vector3d> xs;
    std::vector<double> ys;
    for (std::size_t k = 0; k < keep; ++k) {
      xs.push_back(search.node_positions[by_distance[k].second]);
      ys.push_back(search.node_tau[by_distance[k].second]);
    }
    const backend::GprPrediction gp = backend::gpr_predict(xs, ys, line, backend::GprOptions{});
    double tau_mean = 0.0;
    for (double m : gp.mean) tau_mean += m / static_cast<double>(gp.mean.size());
    log::debug(printf_text("putn: %zu tree nodes, path of %zu nodes, GPR mean tau %.3f",
                           search.node_positions.size(), line.size(), tau_mean));

    const mapping::TerrainMap& map = map_;
    const backend::Attitude attitude = [&map](double x, double y, double yaw, double& cp,
                                              double& cr, double& sp) {
      mapping::TerrainSample s;
      if (map.sample(x, y, yaw, s)) {
        cp = s.cos_phi_x;
        cr = s.cos_phi_y;
        sp = s.sin_vphi_x;
      } else {
        cp = cr = 1.0;
        sp = 0.0;
      }
    };
    double length = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
    // Re-plans: three times the path at v_max, plus 10 s.
    const int max_steps = static_cast<int>((3.0 * length / mpc_.v_max + 10.0) / mpc_.replan_s);
    const backend::NmpcResult roll =
        backend::nmpc_rollout(path, pair.start, attitude, mpc_, max_steps);
    r.evaluations = roll.evaluations;
    r.outer_iterations = roll.steps;
    r.kinematics = roll.kinematics;
    r.plan_ms = clock.ms();
    r.back_end_ms = r.plan_ms - r.front_end_ms;
    assess_output(r, map_, back_end_);
    if (!roll.reached) {
      r.status = PlanStatus::kNotConverged;
      r.message =
          printf_text("NMPC: ended %.2f m from the goal (tolerance %.2f m) after %d re-plans",
                      roll.goal_distance_m, mpc_.goal_tolerance_m, roll.steps);
    }
    return r;
  }

 private:
  const mapping::TerrainMap& map_;
  config::PutnConfig config_;
  config::BackEndOptions back_end_;
  mapping::VoxelGrid grid_;  // built once per map (map building, not planning time)
  frontend::PfRrtStarOptions search_;
  backend::NmpcOptions mpc_;
};

}  // namespace

std::unique_ptr<Method> make_putn(const config::Config& config, const mapping::TerrainMap& map,
                                  const mapping::PointIndex* cloud) {
  if (!cloud) throw InputError("method putn: it plans on the terrain cloud, and none was given");
  return std::make_unique<PutnMethod>(config, map, *cloud);
}

}  // namespace uneven::methods
