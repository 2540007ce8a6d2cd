#pragma once
/// The terrain representation of PUTN (Jian et al., IROS 2022; jianzhuozhuTHU/putn
/// PUTN_classes.cpp; COMPETITORS.md section 1): a boolean voxel grid of the cloud, the surface
/// under an (x, y) point (the top occupied voxel of its column: one surface per column), and
/// the plane-fit traversability tau of a surface point:
///   occupied voxels in a (2k + 1)^2 x 7 box around it (k = radius / resolution), normal n by SVD
///   (oriented up), flatness f = sum (n . (p - c))^4 / (1 + N), slope s = acos(n_z) in degrees,
///   sparsity pi from the share r of the box's empty columns: 1 above ratio_max, linear between
///   ratio_min and ratio_max when the empty columns are clustered (1 / trace of their index
///   covariance > conv_thre), else 0;
///   tau = min(1, w_total (w_flatness f + w_slope s + w_sparsity pi)).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven::mapping {

struct PlaneScoreOptions {
  double radius_m = 1.0;  ///< radius_fit_plane
  double w_total = 0.4, w_flatness = 4000.0, w_slope = 0.4, w_sparsity = 0.4;
  double ratio_min = 0.25, ratio_max = 0.4, conv_thre = 0.1152;
};

/// A surface point with its plane fit.
struct SurfacePlane {
  Eigen::Vector3d surface;  ///< the surface voxel's centre [m]
  Eigen::Vector3d normal;   ///< unit, n_z >= 0
  double flatness = 0.0, slope_deg = 0.0, sparsity = 0.0;
  double tau = 0.0;  ///< traversability cost in [0, 1] (1: worst)
};

class VoxelGrid {
 public:
  /// Voxels of `resolution` over the points' extent; each column keeps its occupied layers.
  VoxelGrid(const std::vector<Point3>& points, double resolution);
  /// A grid from an explicit set of occupied voxel indices (tests), lower corner `origin`.
  VoxelGrid(const Eigen::Vector3d& origin, int nx, int ny,
            const std::vector<Eigen::Vector3i>& occupied, double resolution);

  double resolution() const { return res_; }
  bool occupied(const Eigen::Vector3d& p) const;
  /// The top occupied voxel's centre of the column of (x, y), or nothing (off the grid, empty).
  std::optional<Eigen::Vector3d> surface(double x, double y) const;
  /// The plane fit and tau at a surface point; nothing when the box holds fewer than 3 voxels.
  std::optional<SurfacePlane> fit(const Eigen::Vector3d& surface,
                                  const PlaneScoreOptions& options) const;
  bool in_xy(double x, double y) const;

 private:
  bool column(double x, double y, int& i, int& j) const;
  bool occupied_index(int i, int j, long k) const;
  Eigen::Vector3d centre(int i, int j, long k) const;

  Eigen::Vector3d origin_;  // lower corner of voxel (0, 0, 0)
  double res_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<long>> columns_;  // sorted occupied layers per column (i * ny + j)
  // The same as a dense bit set when it is small enough (the probes' lookups dominate PF-RRT*).
  long k_min_ = 0, nz_ = 0;
  std::vector<std::uint64_t> bits_;
  void build_bits();
};

}  // namespace uneven::mapping
