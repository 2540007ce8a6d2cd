#pragma once
/// Terrain with more than one surface over the same ground (a bridge, a ramp over a floor, an
/// overhang, a building's floors). The pose mapping fits one surface per pose, so such clouds are
/// found and described before mapping, for a warning that says which surface is used.
#include <array>
#include <cstddef>
#include <vector>

#include "uneven/core/frame.hpp"
#include "uneven/core/types.hpp"

namespace uneven::terrain {

/// xy cells whose points fall into two or more height clusters: sorted by z, a cluster ends
/// where the next point lies more than `gap_m` higher.
struct SurfaceLayers {
  double cell_m = 0.0;                ///< xy cell edge used [m]
  double gap_m = 0.0;                 ///< the separation that makes two surfaces [m]
  std::size_t cells_with_points = 0;  ///< cells inside the area holding a point
  std::size_t cells_layered = 0;      ///< of them, cells with two or more clusters
  /// Over the layered cells, local frame: the xy box of the cells, and the z ranges of their
  /// lowest and highest clusters.
  std::array<double, 4> box{0.0, 0.0, 0.0, 0.0};
  std::array<double, 2> lowest_z{0.0, 0.0}, highest_z{0.0, 0.0};
  double share() const {
    return cells_with_points ? static_cast<double>(cells_layered) / cells_with_points : 0.0;
  }
};

/// Counts layered cells of edge `cell_m` (doubled until the area has at most 4 M cells) over the
/// points whose xy lies in `area` = [x_min, x_max, y_min, y_max]. Two passes (each cell's z
/// span, then the points of the cells whose span exceeds the gap), so a single surface costs a
/// pass over the cloud and a few MB.
SurfaceLayers find_surface_layers(const std::vector<Point3>& points,
                                  const std::array<double, 4>& area, double cell_m, double gap_m);

}  // namespace uneven::terrain
