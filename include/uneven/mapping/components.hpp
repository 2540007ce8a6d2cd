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
