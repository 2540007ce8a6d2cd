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
  long unknown_nodes = 0;  ///< nodes without cloud points, filled per the unknown policy
  /// Height at (x, y) by bilinear interpolation (clamped to the grid).
  double height(double x, double y) const;
};

/// Height added to nodes without points when unknown ground counts as occupied: a step the
/// chassis (8 cm clearance) cannot drive over [m].
constexpr double kUnknownWallHeight = 0.3;

/// The ground's height over `area` at spacing `res`, from the cloud (never from the pose map): at
/// each node, the least-squares plane through the points within one spacing of it (in x and y),
/// evaluated at the node (exact on planar ground; their mean with fewer than three points or a
/// degenerate spread). Nodes without points take the mean of their known neighbours, layer by
/// layer inward; under UnknownPolicy::kOccupied they are then raised by kUnknownWallHeight.
/// Throws InputError beyond 4e7 nodes.
HeightGrid build_height_grid(const mapping::PointIndex& index, const PlantArea& area, double res,
                             config::UnknownPolicy policy);

std::unique_ptr<Plant> make_bullet_plant(const Ground& ground, const config::Config& config,
                                         const PlantArea& area);

}  // namespace uneven::tracking
