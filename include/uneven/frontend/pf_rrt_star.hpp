#pragma once
/// PF-RRT* of PUTN (Jian et al., IROS 2022; jianzhuozhuTHU/putn PUTN_planner.cpp;
/// COMPETITORS.md section 1): samples in the plane projected to the surface of a voxel grid,
/// each node lifted by h_surf along its plane-fit normal and scored by its traversability tau
/// (mapping::VoxelGrid::fit). Nearest node by 2D distance, steer at most step_size,
/// neighbours within neighbor_radius (3D), RRT* parent choice and rewiring with the edge cost
/// c = d (1 + 0.1 (1 / (1.0001 - tau_1) + 1 / (1.0001 - tau_2))); an edge is free when a 5 x 5
/// grid of probes (lateral +-0.3 m, along the normal +-0.2 m) at 21 steps meets no occupied
/// voxel. A node within goal_threshold of the target with a free edge to it closes a path;
/// after the first, samples are drawn in the informed ellipse (c_best = path length + 1).
/// Calls of iterations_per_call iterations until one ends with a path, at most max_calls
/// (their 100 ms per call and max_initial_time 1 000 ms, as counts).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/core/status.hpp"
#include "uneven/mapping/voxel_surface.hpp"

namespace uneven::frontend {

struct PfRrtStarOptions {
  mapping::PlaneScoreOptions plane;
  double step_size_m = 0.2, h_surf_m = 0.4, neighbor_radius_m = 1.0, goal_bias = 0.15;
  double goal_threshold_m = 1.0;
  int iterations_per_call = 5000, max_calls = 10;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< the sampling area [m]
};

struct PfRrtStarResult {
  PlanStatus status = PlanStatus::kError;  ///< kOk, kInvalidStart, kInvalidGoal or kNoPath
  std::string message;
  std::vector<Eigen::Vector3d> path;  ///< surface points of the path's nodes, start to goal
  std::vector<Eigen::Vector3d> node_positions;  ///< every tree node (lifted), for the GPR
  std::vector<double> node_tau;
  long long iterations = 0;
  double cost = 0.0;
};

PfRrtStarResult pf_rrt_star(const mapping::VoxelGrid& grid, const Eigen::Vector2d& start,
                            const Eigen::Vector2d& goal, const PfRrtStarOptions& options,
                            std::uint64_t seed);

/// The edge cost of two nodes of traversability tau_1, tau_2 at distance d.
inline double pf_edge_cost(double d, double tau_1, double tau_2) {
  return d * (1.0 + 0.1 * (1.0 / (1.0001 - tau_1) + 1.0 / (1.0001 - tau_2)));
}

}  // namespace uneven::frontend
