#pragma once
/// The bullet plant's parts that do not need Bullet's headers: the heightfield built from the
/// cloud, and the factory (bullet_plant.cpp is the only file that includes Bullet).
#include <memory>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/mapping/point_index.hpp"
#include "uneven/tracking/plant.hpp"

namespace uneven::tracking {

/// Heights on a regular xy grid: node (i, j) at (x0 + i res, y0 + j res), z[j * nx + i].
struct HeightGrid {
  double x0 = 0.0, y0 = 0.0, res = 0.05;
  int nx = 0, ny = 0;
  std::vector<double> z;
  long unknown_nodes = 0;    ///< nodes without points within one spacing (filled)
  long unscanned_nodes = 0;  ///< nodes beyond the scan radius (walls when unknown is occupied)
  /// Height at (x, y) by bilinear interpolation (clamped to the grid).
  double height(double x, double y) const;
};

/// Height added to nodes without points when unknown ground counts as occupied: a step the
/// chassis (8 cm clearance) cannot drive over [m].
constexpr double kUnknownWallHeight = 0.3;

/// The ground's height over `area` at spacing `res`, from the cloud (never from the pose map): at
/// each node, the least-squares plane through the points within one spacing of it (in x and y),
/// evaluated at the node and kept within the points' heights (exact on planar ground inside the
/// scan; their mean with fewer than three points or a degenerate spread). Nodes without points are
/// filled smoothly from the scanned ones (a harmonic membrane: Laplace's equation with the scanned
/// nodes fixed). A node farther than `scan_radius` from every point is unscanned ground (the plant
/// passes the pose map's largest ellipsoid semi-axis, so that gaps between the points of a sparse
/// scan that the map bridges are not walls): under UnknownPolicy::kOccupied it is raised by
/// kUnknownWallHeight. Throws InputError beyond 4e7 nodes.
HeightGrid build_height_grid(const mapping::PointIndex& index, const PlantArea& area, double res,
                             double scan_radius, config::UnknownPolicy policy);

std::unique_ptr<Plant> make_bullet_plant(const Ground& ground,
                                         const config::TrackingOptions& config,
                                         const PlantArea& area);

}  // namespace uneven::tracking
