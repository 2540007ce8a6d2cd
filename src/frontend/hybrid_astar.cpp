// Hybrid A* as the paper's front end, with the authors' defects fixed (DESIGN.md section 3):
// many heading bins, every primitive sample including its end state checked against the map and
// its bounds, the analytic Dubins shot keeps the exact goal pose, a lazily updated binary heap
// (no stale priorities), and a node pool that grows instead of aborting.
#include "hybrid_astar.hpp"

#include <chrono>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "uneven/core/clock.hpp"
#include "uneven/frontend/dubins.hpp"

namespace uneven::frontend {
namespace {

struct Node {
  Pose2 pose;
  double g = 0.0;
  int parent = -1;
  double steer = 0.0;  // primitive that reached this node
  bool closed = false;
};

struct OpenEntry {
  double f;
  int node;
  bool operator<(const OpenEntry& o) const { return f > o.f; }  // min-heap
};

/// Pose after driving arc length `s` forward with curvature `kappa` (exact bicycle kinematics).
Pose2 drive(const Pose2& p, double kappa, double s) {
  if (std::abs(kappa) < 1e-9) return {p.x + s * std::cos(p.yaw), p.y + s * std::sin(p.yaw), p.yaw};
  const double yaw = p.yaw + kappa * s;
  return {p.x + (std::sin(yaw) - std::sin(p.yaw)) / kappa,
          p.y - (std::cos(yaw) - std::cos(p.yaw)) / kappa, wrap_angle(yaw)};
}

}  // namespace

HybridAStar::HybridAStar(const config::FrontEndOptions& config, const mapping::TerrainMap& map)
    : config_(config),
      map_(map),
      checker_(map, config.frontend.occupancy, config.frontend.require_standstill),
      radius_m_(turning_radius(config.vehicle) * config.frontend.turning_radius_factor),
      step_m_(config.frontend.check_step_cells * map.spec().xy_resolution) {}

FrontEndResult HybridAStar::plan(const Pose2& start, const Pose2& goal, std::uint64_t) const {
  // Deterministic search: the seed has no effect.
  const auto t0 = std::chrono::steady_clock::now();
  FrontEndResult result = check_endpoints(checker_, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  const auto& fc = config_.frontend;
  const mapping::GridSpec& g = map_.spec();

  const Pose2 goal_pose{goal.x, goal.y, wrap_angle(goal.yaw)};
  const SegmentPad pad = segment_pad(step_m_, 1.0 / radius_m_);
  auto heuristic = [&](const Pose2& p) {
    return dubins_length(p, goal_pose, radius_m_);  // obstacle-free Dubins length: admissible
  };
  // Dense validity along the Dubins curve from p to the goal; fills `out` (excluding p).
  auto dubins_shot = [&](const Pose2& p, Path& out) {
    const DubinsPath curve(p, goal_pose, radius_m_);
    const double d = curve.length();
    const int n = std::max(1, static_cast<int>(std::ceil(d / step_m_)));
    out.clear();
    Pose2 prev = p;
    for (int k = 1; k <= n; ++k) {
      const Pose2 q = k == n ? goal_pose : curve.at(d * k / n);
      if (!checker_.segment_valid(prev, q, pad.xy, pad.yaw)) return false;
      out.push_back(q);
      prev = q;
    }
    return true;
  };

  const int bins = fc.hybrid_heading_bins;
  const int ncx = static_cast<int>(std::ceil((g.x_max() - g.x_min) / fc.hybrid_cell_m));
  const int ncy = static_cast<int>(std::ceil((g.y_max() - g.y_min) / fc.hybrid_cell_m));
  auto key = [&](const Pose2& p) -> std::int64_t {
    const int ix = std::clamp(static_cast<int>((p.x - g.x_min) / fc.hybrid_cell_m), 0, ncx - 1);
    const int iy = std::clamp(static_cast<int>((p.y - g.y_min) / fc.hybrid_cell_m), 0, ncy - 1);
    int it = static_cast<int>(std::floor((wrap_angle(p.yaw) + kPi) / kTwoPi * bins));
    it = std::clamp(it, 0, bins - 1);
    return (static_cast<std::int64_t>(ix) * ncy + iy) * bins + it;
  };

  std::vector<double> steers;
  const int ns = fc.hybrid_steer_samples;
  for (int i = 0; i < ns; ++i)
    steers.push_back(config_.vehicle.max_steer_rad * (2.0 * i / (ns - 1) - 1.0));
  const int substeps = std::max(1, static_cast<int>(std::ceil(fc.hybrid_step_m / step_m_)));

  std::vector<Node> nodes;
  std::unordered_map<std::int64_t, int> best;  // key -> node with the lowest g so far
  std::priority_queue<OpenEntry> open;
  nodes.push_back({{start.x, start.y, wrap_angle(start.yaw)}, 0.0, -1, 0.0, false});
  best[key(nodes[0].pose)] = 0;
  open.push({heuristic(nodes[0].pose), 0});
  const CpuBudget budget(fc.time_limit_s);  // CPU time: machine load cannot change a status
  long long expansions = 0;
  Path shot;
  int reached = -1;
  bool timed_out = false;
  std::string pocket;  // a tenth into the budget: an endpoint in a closed pocket (tiled maps)
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    Node& n = nodes[top.node];
    if (n.closed || best[key(n.pose)] != top.node) continue;  // stale heap entry
    n.closed = true;
    if (++expansions > fc.hybrid_max_expansions) break;
    if ((expansions & 255) == 0 && budget.exhausted()) {
      timed_out = true;
      break;
    }
    if (expansions == fc.hybrid_max_expansions / kPocketTestDivisor) {
      pocket = closed_pocket_reason(map_, start, goal);
      if (!pocket.empty()) break;
    }
    const Pose2 p = n.pose;
    const double g_cost = n.g;
    if (std::hypot(goal.x - p.x, goal.y - p.y) <= fc.hybrid_shot_distance_m &&
        dubins_shot(p, shot)) {
      reached = top.node;
      break;
    }
    for (double steer : steers) {
      const double kappa = std::tan(steer) / config_.vehicle.wheelbase_m;
      bool ok = true;
      Pose2 q = p;
      for (int k = 1; k <= substeps && ok; ++k) {
        const Pose2 prev = q;
        q = drive(p, kappa, fc.hybrid_step_m * k / substeps);
        ok = checker_.segment_valid(prev, q, pad.xy, pad.yaw);  // end state and bounds included
      }
      if (!ok) continue;
      const std::int64_t kq = key(q);
      mapping::TerrainSample ts;
      const double sigma = map_.sample(q.x, q.y, q.yaw, ts) ? ts.sigma : 0.0;
      const double cost =
          g_cost + fc.hybrid_step_m * (1.0 + fc.hybrid_steer_weight * std::abs(steer) +
                                       fc.hybrid_sigma_weight * sigma);
      const auto it = best.find(kq);
      if (it != best.end() && (nodes[it->second].closed || nodes[it->second].g <= cost)) continue;
      nodes.push_back({q, cost, top.node, steer, false});
      const int id = static_cast<int>(nodes.size()) - 1;
      best[kq] = id;
      open.push({cost + heuristic(q), id});
    }
  }
  result.iterations = expansions;
  result.time_ms = elapsed_ms(t0);
  if (reached < 0) {
    result.status = timed_out ? PlanStatus::kTimeout : PlanStatus::kNoPath;
    result.message = "hybrid_astar: no path after " + std::to_string(expansions) + " expansions" +
                     (timed_out ? " (CPU time limit)" : "") + (pocket.empty() ? "" : ": " + pocket);
    return result;
  }
  // Reconstruct: primitives (densified) from the start, then the Dubins shot.
  std::vector<int> chain;
  for (int id = reached; id >= 0; id = nodes[id].parent) chain.push_back(id);
  Path path{nodes[chain.back()].pose};
  for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it) {
    const Node& nd = nodes[*it];
    const Pose2 from = nodes[nd.parent].pose;
    const double kappa = std::tan(nd.steer) / config_.vehicle.wheelbase_m;
    for (int k = 1; k <= substeps; ++k)
      path.push_back(drive(from, kappa, fc.hybrid_step_m * k / substeps));
  }
  path.insert(path.end(), shot.begin(), shot.end());
  path.front() = {start.x, start.y, wrap_angle(start.yaw)};
  result.status = PlanStatus::kOk;
  result.length_m = path_length(path);
  result.path = std::move(path);
  result.first_solution_ms = result.time_ms = elapsed_ms(t0);
  return result;
}

}  // namespace uneven::frontend
