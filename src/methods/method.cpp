#include "uneven/methods/method.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/core/error.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/methods/krusi.hpp"
#include "uneven/methods/proposed.hpp"
#include "uneven/methods/putn.hpp"
#include "uneven/methods/wang.hpp"

namespace uneven::methods {

const char* method_name(config::MethodKind kind) {
  switch (kind) {
    case config::MethodKind::kProposed:
      return "proposed";
    case config::MethodKind::kWang:
      return "wang";
    case config::MethodKind::kKrusi:
      return "krusi";
    case config::MethodKind::kPutn:
      return "putn";
  }
  return "?";
}

void assess_output(MethodResult& r, const mapping::TerrainMap& map,
                   const config::BackEndOptions& options) {
  r.has_trajectory = true;
  r.assessment = backend::assess(r.kinematics, map, options, &r.dense);
  const double violation = r.assessment.max_rel_violation();
  if (violation > backend::kDenseTolerance) {
    r.status = PlanStatus::kInfeasible;
    r.message = "limits exceeded on the dense check: " + r.assessment.violated();
  } else {
    r.status = PlanStatus::kOk;
  }
}

std::vector<KinematicSample> kinematics_along_velocity(const PiecewiseQuintic& xyz, double dt,
                                                       double start_yaw) {
  std::vector<KinematicSample> out;
  const double total = xyz.total_duration();
  double yaw = start_yaw;
  QuinticCursor cursor(xyz);
  for (long long i = 0;; ++i) {
    const double t = std::min(total, static_cast<double>(i) * dt);
    cursor.seek(t);
    const Eigen::Vector2d p(cursor.value(0, 0), cursor.value(0, 1));
    const Eigen::Vector2d v(cursor.value(1, 0), cursor.value(1, 1));
    const Eigen::Vector2d a(cursor.value(2, 0), cursor.value(2, 1));
    const double speed2 = v(0) * v(0) + v(1) * v(1);
    double rate = 0.0;
    if (speed2 > 1e-6) {
      // Unwrapped: the nearest angle to the previous heading.
      const double heading = std::atan2(v(1), v(0));
      yaw += wrap_angle(heading - yaw);
      rate = (v(0) * a(1) - v(1) * a(0)) / speed2;
    }
    out.push_back({t, p(0), p(1), yaw, v(0), v(1), a(0), a(1), rate});
    if (t >= total) break;
  }
  return out;
}

Path path_through(const std::vector<Eigen::Vector3d>& points, const PosePair& pair) {
  Path path;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(points.size() - 1, i + 1);
    const double yaw =
        a == b ? pair.start.yaw
               : std::atan2(points[b].y() - points[a].y(), points[b].x() - points[a].x());
    path.push_back({points[i].x(), points[i].y(), yaw});
  }
  if (path.empty()) return path;
  path.front() = pair.start;
  path.back() = pair.goal;
  return path;
}

namespace {

/// This project's planner: the configured front end, the initial guesses and the back end.
class ProposedMethod final : public Method {
 public:
  ProposedMethod(const config::Config& config, const mapping::TerrainMap& map)
      : map_(map),
        front_end_(frontend::make_front_end(config::front_end_options(config), map)),
        back_end_(config::back_end_options(config)) {}

  MethodResult plan(const PosePair& pair, std::uint64_t seed) const override {
    PairPlan plan = plan_pair(*front_end_, map_, back_end_, pair, seed);
    MethodResult r;
    r.status = plan.status;
    r.message = std::move(plan.message);
    r.path = std::move(plan.front.path);
    r.front_end_ms = plan.front_end_ms;
    r.back_end_ms = plan.back_end_ms;
    r.plan_ms = plan.plan_ms;
    backend::BackendResult& b = plan.back;
    r.solver_result = b.solver_result;
    r.solver_trace = std::move(b.trace);
    r.line_search_retries = b.line_search_retries;
    if (!b.has_trajectory) return r;
    r.has_trajectory = true;
    r.trajectory = std::move(b.trajectory);
    r.kinematics = std::move(b.kinematics);
    r.assessment = b.assessment;
    r.dense = std::move(b.dense);
    r.outer_iterations = b.outer_iterations;
    r.evaluations = b.evaluations;
    r.cost_initial = b.cost_initial;
    r.cost_final = b.cost_final;
    return r;
  }
  const char* name() const override { return "proposed"; }

 private:
  const mapping::TerrainMap& map_;
  std::unique_ptr<frontend::FrontEnd> front_end_;
  config::BackEndOptions back_end_;
};

}  // namespace

std::unique_ptr<Method> make_method(const config::Config& config, const mapping::TerrainMap& map,
                                    const mapping::PointIndex* cloud) {
  switch (config.method) {
    case config::MethodKind::kProposed:
      return std::make_unique<ProposedMethod>(config, map);
    case config::MethodKind::kWang:
      return make_wang(config, map);
    case config::MethodKind::kKrusi:
      return make_krusi(config, map);
    case config::MethodKind::kPutn:
      return make_putn(config, map, cloud);
  }
  throw InputError(std::string("method: no such method"));
}

}  // namespace uneven::methods
