#pragma once
/// A* over the cells of a terrain surface (Wang et al., 3D2M-planner front_end_Astar.cpp;
/// COMPETITORS.md section 2): their 26-connected surface voxels reduce, with one surface per xy
/// cell, to 8-connected cells whose surface layers differ by at most one voxel
/// (SurfaceGrid::passable). Edge cost: the 3D distance between cell surface points; heuristic:
/// the 3D diagonal distance to the goal times `heuristic_factor`; their bias
/// `field_bias` x F + `height_bias` x h is added to f only, not to g.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "uneven/core/status.hpp"
#include "uneven/mapping/surface.hpp"

namespace uneven::frontend {

struct SurfaceAStarOptions {
  double heuristic_factor = 1.001;
  double field_bias = 10000.0;
  double height_bias = 100000.0;
  long long max_expansions = 1000000;
};

struct SurfaceAStarResult {
  PlanStatus status = PlanStatus::kError;  ///< kOk, kInvalidStart, kInvalidGoal or kNoPath
  std::string message;
  std::vector<Eigen::Vector3d> points;  ///< surface points from the start's cell to the goal's
  long long expansions = 0;
};

/// Searches from the cell of (sx, sy) to the cell of (gx, gy).
SurfaceAStarResult surface_astar(const mapping::SurfaceGrid& surface, double sx, double sy,
                                 double gx, double gy, const SurfaceAStarOptions& options);

/// The 3D diagonal distance (26-connected moves of any length) between two points [m].
double diagonal_distance_3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace uneven::frontend
