#pragma once
/// Connectivity of the traversable ground, and random start-goal pairs drawn from it.
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/core/frame.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::mapping {

/// Column indices (ix * ny + iy) of the largest 8-connected set of xy cells that are traversable
/// at every yaw. Ties go to the component found first in index order. Empty when none is free.
std::vector<std::int64_t> largest_free_component(const TerrainMap& map);

/// A closed pocket proven by closed_pocket: which of its two points lies in it (0 or 1; -1 when
/// nothing is proven) and its size in xy cells.
struct Pocket {
  int point = -1;
  std::int64_t cells = 0;
};
/// Whether (x0, y0) or (x1, y1) lies in a closed pocket without the other: the xy cells free at
/// some yaw that are 8-connected to its cell number at most `max_cells` and do not include the
/// other point's cell. Then no path joins the two at any heading (the test of
/// TerrainMap::region, made locally, for a tiled map that labels no regions; there it fits the
/// tiles it visits). Both points flood in turn, so the cost follows the smaller region. Nothing
/// is proven when the floods meet or both pass max_cells, or a point is off the map or blocked
/// at every yaw (which check_endpoints reports first).
Pocket closed_pocket(const TerrainMap& map, double x0, double y0, double x1, double y1,
                     std::int64_t max_cells);

/// CONTRACT.md section 6: starts and goals at the centres of cells of the largest component, yaw
/// uniform in [-pi, pi), start-goal distance >= min_distance_m; ids 0..count-1. Deterministic for
/// a seed. On a tiled map (whose components are unknown without every tile) the endpoints are
/// drawn from all xy cells traversable at every yaw instead. Throws InputError (naming `source`)
/// when the component is empty or too small for the distance.
std::vector<PosePair> draw_random_pairs(const TerrainMap& map, int count, std::uint64_t seed,
                                        double min_distance_m, const std::string& source);

/// Writes the map at one yaw as a binary PLY point cloud: one vertex per xy cell with x y z in
/// the cloud's frame (doubles), normal nx ny nz, sigma (floats), traversable (0/1) and unknown
/// (0/1). Throws RunError on failure.
void export_ply(const TerrainMap& map, const TerrainFrame& frame, double yaw,
                const std::string& path);

}  // namespace uneven::mapping
