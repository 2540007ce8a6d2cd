#include "uneven/backend/offset_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uneven::backend {

double menger_curvature(const Pose2& a, const Pose2& b, const Pose2& c) {
  const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
               ca = std::hypot(a.x - c.x, a.y - c.y);
  const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double d = ab * bc * ca;
  return d > 1e-12 ? 2.0 * std::abs(cross) / d : 0.0;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Vertices every `spacing` (the last spacing shortened to end at the goal), headings set later.
Path resample(const Path& path, double spacing) {
  return resample_evenly(
      path, spacing,
      [](const Pose2& a, const Pose2& b) { return std::hypot(b.x - a.x, b.y - a.y); },
      [](const Pose2& a, const Pose2& b, double w) {
        return Pose2{a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), 0.0};
      });
}

void set_headings(Path& v) {
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const double a = std::atan2(v[i].y - v[i - 1].y, v[i].x - v[i - 1].x);
    const double b = std::atan2(v[i + 1].y - v[i].y, v[i + 1].x - v[i].x);
    v[i].yaw = wrap_angle(a + 0.5 * wrap_angle(b - a));
  }
}

/// Every pose along the straight edge a -> b (heading along it) is valid.
bool edge_valid(const Pose2& a, const Pose2& b, double step, const PoseTest& valid) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double yaw = std::atan2(b.y - a.y, b.x - a.x);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int k = 1; k <= n; ++k) {
    const double w = static_cast<double>(k) / n;
    if (!valid({a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), yaw})) return false;
  }
  return true;
}

double edge_cost(const Pose2& a, const Pose2& b, const OffsetGraphOptions& o,
                 const PoseCost& roughness) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const Pose2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), std::atan2(b.y - a.y, b.x - a.x)};
  return len * (1.0 + o.weight_roughness * roughness(mid));
}

/// The curvature term at vertex b between a and c: kappa^2 over half of each neighbouring edge.
double bend_cost(const Pose2& a, const Pose2& b, const Pose2& c, const OffsetGraphOptions& o,
                 double* kappa) {
  *kappa = menger_curvature(a, b, c);
  const double ds = 0.5 * (std::hypot(b.x - a.x, b.y - a.y) + std::hypot(c.x - b.x, c.y - b.y));
  return o.weight_curvature * (*kappa) * (*kappa) * ds;
}

/// A point `d` behind the start along its heading, or ahead of the goal: the endpoints' headings
/// enter the curvature at the first and last vertex.
Pose2 behind(const Pose2& p, double d) {
  return {p.x - d * std::cos(p.yaw), p.y - d * std::sin(p.yaw), p.yaw};
}

}  // namespace

double offset_path_cost(const Path& v, const OffsetGraphOptions& o, const PoseCost& roughness) {
  double cost = 0.0, kappa = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) cost += edge_cost(v[i - 1], v[i], o, roughness);
  for (std::size_t i = 1; i + 1 < v.size(); ++i)
    cost += bend_cost(v[i - 1], v[i], v[i + 1], o, &kappa);
  if (v.size() >= 2) {
    cost += bend_cost(behind(v.front(), o.spacing_m), v.front(), v[1], o, &kappa);
    cost += bend_cost(v[v.size() - 2], v.back(), behind(v.back(), -o.spacing_m), o, &kappa);
  }
  return cost;
}

OffsetGraphResult optimize_offsets(const Path& path, const OffsetGraphOptions& o,
                                   const PoseTest& valid, const PoseCost& roughness) {
  OffsetGraphResult r;
  Path current = resample(path, o.spacing_m);
  set_headings(current);
  r.cost_initial = offset_path_cost(current, o, roughness);
  double best_cost = r.cost_initial;
  double delta = o.initial_offset_m;
  const int k = o.offsets_per_side;
  for (int it = 0; it < o.iterations && current.size() > 2; ++it, delta *= 0.5) {
    const std::size_t n = current.size();
    // Candidates per layer: the ends fixed, every inner vertex offset along its normal.
    std::vector<std::vector<Pose2>> layer(n);
    layer[0] = {current[0]};
    layer[n - 1] = {current[n - 1]};
    for (std::size_t i = 1; i + 1 < n; ++i)
      for (int j = -k; j <= k; ++j) {
        const double nx = -std::sin(current[i].yaw), ny = std::cos(current[i].yaw);
        const Pose2 p{current[i].x + j * delta * nx, current[i].y + j * delta * ny, current[i].yaw};
        if (valid(p))
          layer[i].push_back(p);
        else if (j == 0)
          layer[i].push_back(p);  // the current path stays a candidate
      }
    // best[i][a][b]: cheapest path to layer i ending with candidates a (layer i-1), b (layer i).
    std::vector<std::vector<std::vector<double>>> best(n);
    std::vector<std::vector<std::vector<int>>> from(n);
    best[1].assign(layer[0].size(), std::vector<double>(layer[1].size(), kInf));
    from[1].assign(layer[0].size(), std::vector<int>(layer[1].size(), -1));
    const Pose2 before = behind(current.front(), o.spacing_m);
    const Pose2 after = behind(current.back(), -o.spacing_m);
    for (std::size_t b = 0; b < layer[1].size(); ++b) {
      double kappa = 0.0;
      const double bend = bend_cost(before, layer[0][0], layer[1][b], o, &kappa);
      if (kappa <= o.kappa_max && edge_valid(layer[0][0], layer[1][b], o.check_step_m, valid))
        best[1][0][b] = edge_cost(layer[0][0], layer[1][b], o, roughness) + bend;
    }
    for (std::size_t i = 2; i < n; ++i) {
      const auto& before_layer = layer[i - 2];
      const auto& middle_layer = layer[i - 1];
      const auto& next_layer = layer[i];
      best[i].assign(middle_layer.size(), std::vector<double>(next_layer.size(), kInf));
      from[i].assign(middle_layer.size(), std::vector<int>(next_layer.size(), -1));
      for (std::size_t b = 0; b < middle_layer.size(); ++b)
        for (std::size_t c = 0; c < next_layer.size(); ++c) {
          if (!edge_valid(middle_layer[b], next_layer[c], o.check_step_m, valid)) continue;
          const double e = edge_cost(middle_layer[b], next_layer[c], o, roughness);
          for (std::size_t a = 0; a < before_layer.size(); ++a) {
            const double prior = best[i - 1][a][b];
            if (!std::isfinite(prior)) continue;
            double kappa = 0.0;
            const double bend =
                bend_cost(before_layer[a], middle_layer[b], next_layer[c], o, &kappa);
            if (kappa > o.kappa_max) continue;
            const double total = prior + e + bend;
            if (total < best[i][b][c]) {
              best[i][b][c] = total;
              from[i][b][c] = static_cast<int>(a);
            }
          }
        }
    }
    // The best end state, then back along `from`.
    double end_cost = kInf;
    int eb = -1;
    for (std::size_t b = 0; b < layer[n - 2].size(); ++b) {
      double kappa = 0.0;
      const double bend = bend_cost(layer[n - 2][b], layer[n - 1][0], after, o, &kappa);
      if (kappa <= o.kappa_max && best[n - 1][b][0] + bend < end_cost) {
        end_cost = best[n - 1][b][0] + bend;
        eb = static_cast<int>(b);
      }
    }
    if (eb < 0 || !(end_cost < best_cost - 1e-12)) continue;  // never worse than the current path
    std::vector<int> pick(n, 0);
    pick[n - 2] = eb;
    for (std::size_t i = n - 1; i >= 2; --i)
      pick[i - 2] =
          from[i][static_cast<std::size_t>(pick[i - 1])][static_cast<std::size_t>(pick[i])];
    Path next(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = layer[i][static_cast<std::size_t>(pick[i])];
    set_headings(next);
    current = std::move(next);
    best_cost = offset_path_cost(current, o, roughness);
  }
  r.vertices = current;
  r.cost_final = best_cost;
  return r;
}

}  // namespace uneven::backend
