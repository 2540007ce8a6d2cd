#pragma once
/// Iterative ellipsoid plane fitting at one pose (DESIGN.md section 2.1, Algorithm 1).
#include <cstdint>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"

namespace uneven::mapping {

class PointIndex;

/// Result of fitting the terrain under one pose.
struct PlaneFit {
  double z = 0.0;      ///< mean height of the points of the last ellipsoid [m]
  double sigma = 0.0;  ///< sigma_scale * l0 / (l0 + l1 + l2); 1 for a degenerate (1-point) fit
  double a = 0.0, b = 0.0, c = 1.0;  ///< unit body normal, c >= 0
  int points = 0;                    ///< points in the last ellipsoid
  bool unknown = false;  ///< too few points: values are the flat default at the query height
};

/// Reusable scratch space, one per thread, so fitting allocates nothing per cell.
/// The buffers only grow (their sizes are capacities; `count` entries are the column's), so a
/// gather neither reallocates nor clears memory it then overwrites.
struct FitWorkspace {
  std::vector<float> dx, dy, dz;      ///< candidate points relative to the column centre
  std::vector<std::int32_t> mask;     ///< 1 where a candidate lies inside the ellipsoid
  std::vector<std::uint32_t> inside;  ///< the candidates inside the ellipsoid
  std::size_t count = 0;              ///< candidates gathered
  double cx = 0.0, cy = 0.0;          ///< column centre the candidates are relative to
};

/// Fits with the parameters of `m`. Thread-safe with one workspace per thread.
class PlaneFitter {
 public:
  PlaneFitter(const PointIndex& index, const config::MappingConfig& m);

  /// Loads into `ws` every point that any ellipsoid of a pose at (x, y) can reach (any yaw).
  void gather_column(double x, double y, FitWorkspace& ws) const;
  /// Fits at (x, y, yaw) using the column gathered for this (x, y).
  PlaneFit fit(double x, double y, double yaw, FitWorkspace& ws) const;
  /// Convenience: gather and fit at one pose.
  PlaneFit fit_pose(double x, double y, double yaw) const;

  /// Radius around the column centre that contains every ellipsoid of any yaw [m].
  double column_radius() const { return column_radius_; }

 private:
  /// The first iteration's height: the nearest point's, or per mapping.surface.
  double start_height(double px, double py, const FitWorkspace& ws) const;

  const PointIndex& index_;
  config::MappingConfig m_;
  double column_radius_;
};

}  // namespace uneven::mapping
