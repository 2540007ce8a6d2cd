#pragma once
/// Construction of the pose map from a preprocessed cloud, in parallel over grid columns.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/pose_map.hpp"

namespace uneven::mapping {

class PlaneFitter;
struct FitWorkspace;

/// The edge of the point index's xy buckets for the plane fits of `m` [m]: about half the
/// ellipsoid's long axis keeps the column gather tight. The full build and the tiles share it, so
/// the gathered candidates (and the floating-point sums) come in the same order.
inline double fit_bucket_m(const config::MappingConfig& m) {
  return std::max(0.05, 0.5 * m.ellipsoid[0]);
}

/// The nyaw cells of xy cell (ix, iy) of `spec`: one column gather, then a fit per yaw. The full
/// build and the tiles both go through here, so their values are identical.
void fit_column(const PlaneFitter& fitter, const GridSpec& spec, int ix, int iy, FitWorkspace& ws,
                CellValue* cells, std::uint8_t* flags);

struct BuildStats {
  double seconds = 0.0;
  int threads = 1;
};

/// Builds every cell of the grid of `m` (DESIGN.md 2.1). `jobs` = 0 uses all cores. The result
/// does not depend on `jobs` (cells are independent and computed by the same code).
/// Shows a progress bar on a terminal when `progress` is set.
PoseMap build_pose_map(const std::vector<Point3>& points, const config::MappingConfig& m, int jobs,
                       bool progress, BuildStats* stats = nullptr);
/// The same over the grid `spec` (local frame).
PoseMap build_pose_map(const std::vector<Point3>& points, const GridSpec& spec,
                       const config::MappingConfig& m, int jobs, bool progress,
                       BuildStats* stats = nullptr);

}  // namespace uneven::mapping
