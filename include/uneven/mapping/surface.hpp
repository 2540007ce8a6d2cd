#pragma once
/// A terrain surface on a regular xy grid, one surface per cell, with the travel cost, penalty
/// field and obstacle distance of Wang et al. (arXiv 2302.03323, ZJU-FAST-Lab/3D2M-planner
/// PCSmap_manager.cpp; COMPETITORS.md section 2). Their map is 3D voxels; on terrain with one
/// surface per xy cell a voxel column reduces to its surface height, and the 3D quantities to
/// these:
/// - height h(i, j): the mean of the pose map's fitted heights at four opposite yaws (which
///   cancels the forward offset of the fit); no ground where all four are unknown (unless the
///   map's unknown ground counts as free: SurfaceOptions::unknown);
/// - travel cost c = scale * [(|h(i+1,j) - 2 h(i,j) + h(i-1,j)| - voxel) + (same along y - voxel)],
///   0 below `cost_floor`, clamped at `cost_cap` (their mass-centre second differences, with
///   the mass centres at the cell centres, so that only the height part remains);
/// - penalty field F(q) = max over cells s of c(s) (R - |q - s|) / R within R = field_radius_m;
/// - obstacles: cells without ground and cells more than one voxel above an 8-neighbour (a wall
///   seen from the lower side); `distance` is the xy distance to the nearest obstacle cell
///   centre, capped at `clearance_m`.
#include <Eigen/Core>
#include <vector>

#include "uneven/mapping/query.hpp"

namespace uneven::mapping {

struct SurfaceOptions {
  double cell_m = 0.1;          ///< xy cell edge [m]
  double voxel_m = 0.2;         ///< the height quantum of a climbable step [m]
  double cost_scale = 40.0;     ///< travel cost factor [1/m]
  double cost_floor = 100.0;    ///< costs below are 0 [-]
  double cost_cap = 400.0;      ///< costs above are clamped [-]
  double field_radius_m = 2.5;  ///< penalty field decay radius [m]
  double clearance_m = 1.5;     ///< obstacle distances are capped here [m]
  /// Cells whose plane fits are unknown are ground at the map's stored height (kFree: as the
  /// map's traversability and the dense check treat them under mapping.unknown_policy free) or
  /// have none (kOccupied).
  config::UnknownPolicy unknown = config::UnknownPolicy::kOccupied;
};

class SurfaceGrid {
 public:
  /// The surface of `map` over its whole area.
  SurfaceGrid(const TerrainMap& map, const SurfaceOptions& options);
  /// A surface from given heights (row-major by x then y: heights[i * ny + j]; NaN = no
  /// ground), lower corner (x_min, y_min): tests and generated terrain.
  SurfaceGrid(double x_min, double y_min, int nx, int ny, std::vector<double> heights,
              const SurfaceOptions& options);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_m() const { return options_.cell_m; }
  const SurfaceOptions& options() const { return options_; }
  Eigen::Vector2d centre(int i, int j) const {
    return {x_min_ + (i + 0.5) * options_.cell_m, y_min_ + (j + 0.5) * options_.cell_m};
  }
  /// The cell containing (x, y); false when off the grid.
  bool cell_of(double x, double y, int& i, int& j) const;

  bool ground(int i, int j) const { return heights_[idx(i, j)] == heights_[idx(i, j)]; }
  double height(int i, int j) const { return heights_[idx(i, j)]; }
  /// The voxel layer of the surface: floor(h / voxel_m).
  long voxel(int i, int j) const { return voxels_[idx(i, j)]; }
  bool obstacle(int i, int j) const { return obstacle_[idx(i, j)] != 0; }
  double cost(int i, int j) const { return cost_[idx(i, j)]; }
  double field(int i, int j) const { return field_[idx(i, j)]; }
  double distance(int i, int j) const { return distance_[idx(i, j)]; }
  /// A move between 8-neighbours (i, j) -> (k, l) on the surface: both have ground and their
  /// voxel layers differ by at most one (a 26-connected step of voxels).
  bool passable(int i, int j, int k, int l) const {
    return ground(i, j) && ground(k, l) && std::abs(voxel(i, j) - voxel(k, l)) <= 1;
  }

  /// Bilinear interpolation between cell centres (held constant beyond the outer centres),
  /// with the gradient in (x, y) when `grad` is given.
  double field_at(double x, double y, Eigen::Vector2d* grad = nullptr) const;
  double distance_at(double x, double y, Eigen::Vector2d* grad = nullptr) const;
  /// The surface height at (x, y): bilinear over the neighbouring cells with ground (the nearest
  /// cell's height where none has); NaN off the grid.
  double height_at(double x, double y) const;

 private:
  std::size_t idx(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(ny_) +
           static_cast<std::size_t>(j);
  }
  void derive();  // voxels, costs, field, obstacles and distances from the heights
  double bilinear(const std::vector<double>& v, double x, double y, Eigen::Vector2d* grad) const;

  double x_min_ = 0.0, y_min_ = 0.0;
  int nx_ = 0, ny_ = 0;
  SurfaceOptions options_;
  std::vector<double> heights_, cost_, field_, distance_;
  std::vector<long> voxels_;
  std::vector<unsigned char> obstacle_;
};

}  // namespace uneven::mapping
