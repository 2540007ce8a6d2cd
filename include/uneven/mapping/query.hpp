#pragma once
/// Queries of the pose map: interpolated values with exact gradients, and traversability.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/pose_map.hpp"
#include "uneven/mapping/tiles.hpp"

namespace uneven::mapping {

/// Terrain under a pose and the terrain factors of DESIGN.md 2.2, each with its gradient with
/// respect to (x [m], y [m], yaw [rad]). Angles: phi_* between a body axis and its horizontal
/// heading, vphi_* the elevation of a body axis above the horizontal plane, xi the inclination.
struct TerrainSample {
  double z = 0.0, sigma = 0.0;       ///< height [m], roughness [-]
  double a = 0.0, b = 0.0, c = 1.0;  ///< unit body normal z_b
  double cos_phi_x = 1.0, cos_phi_y = 1.0;
  double sin_vphi_x = 0.0, sin_vphi_y = 0.0;
  double cos_xi = 1.0;  ///< = c
  Eigen::Vector3d d_z = Eigen::Vector3d::Zero(), d_sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_a = Eigen::Vector3d::Zero(), d_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_c = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_cos_phi_x = Eigen::Vector3d::Zero(), d_cos_phi_y = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_sin_vphi_x = Eigen::Vector3d::Zero(), d_sin_vphi_y = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_cos_xi = Eigen::Vector3d::Zero();
};

/// What a tiled map is computed from (mapping/tiles.hpp); the map adds its traversability.
struct TiledSource {
  std::vector<Point3> points;  ///< preprocessed cloud, local frame
  GridSpec spec;
  config::MappingConfig mapping;
  TileOptions options;  ///< `blocked` is set by the map
};

/// Read-only view of a pose map with the traversability of the configured limits: a whole grid in
/// memory, or a tiled one computed on demand (field scale). Thread-safe for concurrent queries.
class TerrainMap {
 public:
  TerrainMap(PoseMap map, const config::LimitsConfig& limits, config::UnknownPolicy unknown);
  TerrainMap(TiledSource source, const config::LimitsConfig& limits, config::UnknownPolicy unknown);

  /// The whole grid; only for a map that is not tiled (asserted).
  const PoseMap& pose_map() const;
  const GridSpec& spec() const { return spec_; }
  /// The tiles of a tiled map, else null.
  const TileStore* tiles() const { return tiles_.get(); }

  /// The values and flag of one cell (a tiled map fits it on first use). The reference is good
  /// until this thread's next query.
  const CellValue& cell(int ix, int iy, int k) const {
    if (tiles_) {
      std::size_t i;
      return tiles_->cell_at(ix, iy, k, i).cells[i];
    }
    return map_.at(ix, iy, k);
  }
  std::uint8_t flag(int ix, int iy, int k) const {
    if (tiles_) {
      std::size_t i;
      return tiles_->cell_at(ix, iy, k, i).flags[i];
    }
    return map_.flag(ix, iy, k);
  }

  /// True when (x, y) lies inside the grid bounds.
  bool in_bounds(double x, double y) const { return spec_.contains(x, y); }

  /// Trilinear interpolation of (z, sigma, a, b) over (x, y, yaw), yaw wrapped on the periodic
  /// ring (clamped in the reference layout), then the derived factors; no allocation. Near the
  /// border (within half a cell) values are held constant outward. Returns false, leaving `out`
  /// untouched, when (x, y) is off the map or not finite.
  bool sample(double x, double y, double yaw, TerrainSample& out) const;
  /// The same with cos(yaw) and sin(yaw) given.
  bool sample(double x, double y, double yaw, double cos_yaw, double sin_yaw,
              TerrainSample& out) const;

  /// The back end's traversability constraints on the interpolated values at the pose:
  /// sigma <= sigma_max and c >= c_min (only the channels they need; no gradients), and with
  /// `standstill` also can_stand (from the same interpolation). False off the map.
  bool interpolated_traversable(double x, double y, double yaw, bool standstill = false) const;

  /// The motor can hold the robot still at the pose: gravity along its body axis on the
  /// interpolated map, g |sin vphi_x|, is within limits.a_lon_mps2 (c_min allows steeper ground
  /// than a_lon holds: 37 against 31 degrees with the reference limits). `gravity_along`, when
  /// given, receives g |sin vphi_x| [m/s^2]. False off the map.
  bool can_stand(double x, double y, double yaw, double* gravity_along = nullptr) const;

  /// Traversability of the cell containing the pose (yaw-aware): c >= c_min, sigma <= sigma_max,
  /// and known ground unless mapping.unknown_policy is free. False off the map.
  bool traversable(double x, double y, double yaw) const;
  /// traversable(), and with `standstill` the robot can stand still on that cell's plane
  /// (gravity along the body within limits.a_lon_mps2): the pose rule on one cell's values,
  /// without the interpolation over eight (for the front end's guide, which tests many poses).
  bool cell_valid(double x, double y, double yaw, bool standstill) const;
  /// The 8-connected region of xy cells traversable at some yaw that contains (x, y), or -1
  /// (off the map, or blocked at every yaw). Poses in different regions have no path between
  /// them at any heading; the same region does not promise one. A tiled map does not label its
  /// regions (that needs every tile): kRegionUnknown for every pose on it.
  int region(double x, double y) const;
  static constexpr int kRegionUnknown = -2;
  /// The authors' front-end rule: (x, y) is blocked when any yaw of its column is blocked.
  bool traversable_any_yaw(double x, double y) const;
  bool cell_traversable(int ix, int iy, int k) const {
    if (tiles_) {
      std::size_t i;
      return tiles_->cell_at(ix, iy, k, i).occupancy[i] == 0;
    }
    return occupancy_[static_cast<std::size_t>(spec_.index(ix, iy, k))] == 0;
  }
  bool column_traversable(int ix, int iy) const {
    if (tiles_) return tiled_column_traversable(ix, iy);
    return column_blocked_[static_cast<std::size_t>(ix) * spec_.ny + iy] == 0;
  }
  /// column_traversable computed from a direct column fit on a tiled map (no tile is built: for
  /// probing many scattered cells, e.g. drawing pairs); the same as column_traversable otherwise.
  bool column_traversable_probe(int ix, int iy) const;
  bool cell_unknown(int ix, int iy, int k) const { return flag(ix, iy, k) & kUnknown; }

  /// Shares of all cells: known free + known blocked + unknown = 1 (unknown cells count as
  /// free or blocked per mapping.unknown_policy in traversability, not here).
  struct Fractions {
    double free = 0.0, blocked = 0.0, unknown = 0.0;
    double free_columns = 0.0;    ///< xy cells traversable at every yaw
    double ground_columns = 0.0;  ///< xy cells with ground (a plane fit) at some yaw: coverage
    /// Unknown cells among those of the xy cells with ground: gaps of a thin cloud scattered over
    /// scanned ground (an ellipsoid too small for mapping.min_points at some yaws), not holes.
    double unknown_on_ground = 0.0;
    /// 0: counted over every cell. A tiled map estimates the shares from this many xy cells on a
    /// regular lattice, fitted directly (a count over every cell would build every tile).
    std::int64_t sampled_columns = 0;
  };
  Fractions fractions() const;

 private:
  /// Trilinear interpolation of sigma, a and b only (no gradients); false off the map.
  bool interpolate(double x, double y, double yaw, double& sigma, double& a, double& b) const;
  /// Calls visit(corner) with corner(i, j, k) the cell at (xs[i], ys[j], ts[k]).
  template <class Visit>
  void visit_corners(const int xs[2], const int ys[2], const int ts[2], Visit&& visit) const;
  /// g |sin vphi_x| for the normal (a, b) at heading `yaw` [m/s^2].
  static double gravity_along_body(double a, double b, double yaw);
  void label_regions();
  bool tiled_column_traversable(int ix, int iy) const;
  /// The cell is blocked under the limits and the unknown policy.
  static bool blocked(const CellValue& v, std::uint8_t flag, const config::LimitsConfig& limits,
                      config::UnknownPolicy unknown);

  /// The xy cell of (x, y); false when it is not finite or off the map.
  bool xy_cell(double x, double y, int& ix, int& iy) const;

  GridSpec spec_;
  PoseMap map_;
  std::shared_ptr<const TileStore> tiles_;
  config::LimitsConfig limits_;
  config::UnknownPolicy unknown_;
  std::vector<std::uint8_t> occupancy_;       // per cell, 1 = blocked
  std::vector<std::uint8_t> column_blocked_;  // per (ix, iy)
  std::vector<std::int32_t> region_;          // per (ix, iy): label_regions()
};

/// Derived factors from (a, b) and their gradients at heading `yaw` (DESIGN.md 2.2), with the
/// square roots and divisions guarded. Exposed for tests and for the simulator.
void terrain_factors(double yaw, TerrainSample& s);
/// The same with cos(yaw) and sin(yaw) given (the back end has them already).
void terrain_factors(double cos_yaw, double sin_yaw, TerrainSample& s);

}  // namespace uneven::mapping
