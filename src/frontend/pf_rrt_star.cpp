#include "uneven/frontend/pf_rrt_star.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"

namespace uneven::frontend {
namespace {

struct Node {
  Eigen::Vector3d position;  // lifted by h_surf along the normal
  mapping::SurfacePlane plane;
  int parent = -1;
  double cost = 0.0;
  std::vector<int> children;
};

class Planner {
 public:
  Planner(const mapping::VoxelGrid& grid, const PfRrtStarOptions& o, std::uint64_t seed)
      : grid_(grid), o_(o), rng_(derive_seed(seed, 7)) {}

  bool make_node(const Eigen::Vector2d& p, Node& out) const {
    const auto s = grid_.surface(p.x(), p.y());
    if (!s) return false;
    const auto plane = grid_.fit(*s, o_.plane);
    if (!plane) return false;
    out.plane = *plane;
    out.position = *s + o_.h_surf_m * plane->normal;
    return true;
  }

  /// Their probe grid along the edge: 21 steps, 5 x 5 probes across it and along the normal.
  bool free(const Node& a, const Node& b) const {
    const Eigen::Vector3d diff = b.position - a.position;
    const Eigen::Vector3d dn = b.plane.normal - a.plane.normal;
    for (int i = 0; i <= 20; ++i) {
      const double w = i / 20.0;
      const Eigen::Vector3d c = a.position + w * diff;
      Eigen::Vector3d ez = (a.plane.normal + w * dn).normalized();
      Eigen::Vector3d ex = diff - diff.dot(ez) * ez;  // theirs subtracts along diff (a typo)
      if (ex.norm() < 1e-9) ex = Eigen::Vector3d::UnitX();
      ex.normalize();
      const Eigen::Vector3d ey = ez.cross(ex);
      for (int y = -2; y <= 2; ++y)
        for (int z = -2; z <= 2; ++z)
          if (grid_.occupied(c + 0.15 * y * ey + 0.1 * z * ez)) return false;
    }
    return true;
  }

  double edge(const Node& a, const Node& b) const {
    return pf_edge_cost((a.position - b.position).norm(), a.plane.tau, b.plane.tau);
  }

  Eigen::Vector2d sample(const Node& target, double c_best, const Eigen::Vector2d& s2,
                         const Eigen::Vector2d& g2) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (std::isfinite(c_best)) {
      // Uniform in the ellipse with foci start and goal and major axis c_best.
      const double c_min = (g2 - s2).norm();
      const double a = 0.5 * c_best,
                   b = 0.5 * std::sqrt(std::max(0.0, c_best * c_best - c_min * c_min));
      const double r = std::sqrt(u(rng_)), t = kTwoPi * u(rng_);
      const double ang = std::atan2(g2.y() - s2.y(), g2.x() - s2.x());
      const Eigen::Vector2d local(a * r * std::cos(t), b * r * std::sin(t));
      return 0.5 * (s2 + g2) +
             Eigen::Vector2d(std::cos(ang) * local.x() - std::sin(ang) * local.y(),
                             std::sin(ang) * local.x() + std::cos(ang) * local.y());
    }
    if (u(rng_) < o_.goal_bias) return target.position.head<2>();
    return {o_.x_min + u(rng_) * (o_.x_max - o_.x_min), o_.y_min + u(rng_) * (o_.y_max - o_.y_min)};
  }

  /// Lowers the cost of every descendant of `root` by `delta` (iteratively: trees run deep).
  void shift_costs(int root, double delta) {
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      for (int c : nodes_[static_cast<std::size_t>(k)].children) {
        nodes_[static_cast<std::size_t>(c)].cost -= delta;
        stack.push_back(c);
      }
    }
  }

  bool is_ancestor(int a, int of) const {
    for (int k = nodes_[static_cast<std::size_t>(of)].parent; k >= 0;
         k = nodes_[static_cast<std::size_t>(k)].parent)
      if (k == a) return true;
    return false;
  }

  PfRrtStarResult run(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
    PfRrtStarResult r;
    Node origin, target;
    if (!make_node(start, origin)) {
      r.status = PlanStatus::kInvalidStart;
      r.message = "start: no surface to fit a plane to";
      return r;
    }
    if (!make_node(goal, target)) {
      r.status = PlanStatus::kInvalidGoal;
      r.message = "goal: no surface to fit a plane to";
      return r;
    }
    nodes_.push_back(origin);
    std::vector<int> close;  // nodes that reach the target
    double best = std::numeric_limits<double>::infinity(), c_best = best;
    int best_node = -1;
    for (int call = 0; call < o_.max_calls && best_node < 0; ++call) {
      for (int it = 0; it < o_.iterations_per_call; ++it) {
        ++r.iterations;
        const Eigen::Vector2d q = sample(target, c_best, start, goal);
        // Nearest by 2D distance.
        std::size_t near = 0;
        double dn = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < nodes_.size(); ++i) {
          const double d = (nodes_[i].position.head<2>() - q).squaredNorm();
          if (d < dn) {
            dn = d;
            near = i;
          }
        }
        Eigen::Vector2d step = q - nodes_[near].position.head<2>();
        if (step.norm() > o_.step_size_m) step *= o_.step_size_m / step.norm();
        Node n;
        if (!make_node(nodes_[near].position.head<2>() + step, n)) continue;
        if (!grid_.in_xy(n.position.x(), n.position.y())) continue;
        std::vector<std::pair<int, double>> nb;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
          if ((nodes_[i].position - n.position).norm() < o_.neighbor_radius_m && free(nodes_[i], n))
            nb.emplace_back(static_cast<int>(i), edge(nodes_[i], n));
        if (nb.empty()) continue;  // too far from the tree: discarded, as theirs
        double min_cost = std::numeric_limits<double>::infinity();
        for (const auto& [i, c] : nb)
          if (nodes_[static_cast<std::size_t>(i)].cost + c < min_cost) {
            min_cost = nodes_[static_cast<std::size_t>(i)].cost + c;
            n.parent = i;
          }
        n.cost = min_cost;
        const int id = static_cast<int>(nodes_.size());
        nodes_.push_back(n);
        nodes_[static_cast<std::size_t>(n.parent)].children.push_back(id);
        for (const auto& [i, c] : nb) {  // rewire
          Node& m = nodes_[static_cast<std::size_t>(i)];
          const double through = nodes_[static_cast<std::size_t>(id)].cost + c;
          // A real improvement, never onto an ancestor: coincident nodes have edges of cost 0, and
          // rounding in the costs shifted down a subtree could otherwise close a cycle.
          if (through < m.cost - 1e-9 && !is_ancestor(i, id)) {
            auto& siblings = nodes_[static_cast<std::size_t>(m.parent)].children;
            siblings.erase(std::remove(siblings.begin(), siblings.end(), i), siblings.end());
            const double delta = m.cost - through;
            m.parent = id;
            m.cost = through;
            nodes_[static_cast<std::size_t>(id)].children.push_back(i);
            shift_costs(i, delta);
          }
        }
        const Node& added = nodes_[static_cast<std::size_t>(id)];
        if ((added.position - target.position).norm() < o_.goal_threshold_m && free(added, target))
          close.push_back(id);
        for (int c : close) {
          const double total = nodes_[static_cast<std::size_t>(c)].cost +
                               edge(nodes_[static_cast<std::size_t>(c)], target);
          if (total < best) {
            best = total;
            best_node = c;
          }
        }
        if (best_node >= 0) {
          // The informed set: the path's length (not its cost) plus 1 m, as theirs.
          double length =
              (nodes_[static_cast<std::size_t>(best_node)].position - target.position).norm();
          for (int k = best_node; nodes_[static_cast<std::size_t>(k)].parent >= 0;
               k = nodes_[static_cast<std::size_t>(k)].parent)
            length += (nodes_[static_cast<std::size_t>(k)].position -
                       nodes_[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(k)].parent)]
                           .position)
                          .norm();
          c_best = length + 1.0;
        }
      }
    }
    for (const Node& n : nodes_) {
      r.node_positions.push_back(n.position);
      r.node_tau.push_back(n.plane.tau);
    }
    if (best_node < 0) {
      r.status = PlanStatus::kNoPath;
      r.message = printf_text("pf-rrt*: no path after %lld iterations (%d calls)", r.iterations,
                              o_.max_calls);
      return r;
    }
    r.path.push_back(target.plane.surface);
    for (int k = best_node; k >= 0; k = nodes_[static_cast<std::size_t>(k)].parent)
      r.path.push_back(nodes_[static_cast<std::size_t>(k)].plane.surface);
    std::reverse(r.path.begin(), r.path.end());
    r.cost = best;
    r.status = PlanStatus::kOk;
    return r;
  }

 private:
  const mapping::VoxelGrid& grid_;
  PfRrtStarOptions o_;
  std::mt19937_64 rng_;
  std::vector<Node> nodes_;
};

}  // namespace

PfRrtStarResult pf_rrt_star(const mapping::VoxelGrid& grid, const Eigen::Vector2d& start,
                            const Eigen::Vector2d& goal, const PfRrtStarOptions& options,
                            std::uint64_t seed) {
  Planner p(grid, options, seed);
  return p.run(start, goal);
}

}  // namespace uneven::frontend
