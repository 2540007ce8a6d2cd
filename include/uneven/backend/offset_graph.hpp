#pragma once
/// The local path optimisation of Krüsi et al. (COMPETITORS.md section 3), as its
/// re-implementation describes it: vertices every `spacing_m` along the path each get offsets
/// to the left and right (along the path's normal), a layered graph over the offsets is searched
/// for the cheapest path whose every edge is valid and whose discrete curvature stays within
/// the limit, and the offsets shrink (halve) over the iterations. Cost: length + weight_curvature
/// x sum kappa^2 ds + weight_roughness x sum roughness ds. The current path is one of the
/// candidates, and a result that costs more is not taken: the cost never rises.
#include <functional>

#include "uneven/core/path.hpp"

namespace uneven::backend {

struct OffsetGraphOptions {
  double spacing_m = 0.5;          ///< vertex spacing along the path [m]
  int offsets_per_side = 3;        ///< candidates left and right of each vertex [-]
  double initial_offset_m = 0.15;  ///< spacing of the candidates at the first iteration [m]
  int iterations = 5;              ///< the spacing halves after each [-]
  double kappa_max = 2.0;          ///< discrete (Menger) curvature limit at every vertex [1/m]
  double weight_curvature = 1.0;   ///< [m]
  double weight_roughness = 1.0;   ///< [-]
  double check_step_m = 0.0125;    ///< validity checks along each edge [m]
};

/// Validity of a pose, and the roughness cost per metre there.
using PoseTest = std::function<bool(const Pose2&)>;
using PoseCost = std::function<double(const Pose2&)>;

struct OffsetGraphResult {
  Path vertices;              ///< the optimised path's vertices, headings along the path
  double cost_initial = 0.0;  ///< of the input path resampled at spacing_m
  double cost_final = 0.0;
};

/// Optimises a forward path (start and goal fixed). The input's resampled vertices must be valid
/// and within kappa_max (a path of the curvature-limited search is).
OffsetGraphResult optimize_offsets(const Path& path, const OffsetGraphOptions& options,
                                   const PoseTest& valid, const PoseCost& roughness);

/// Discrete curvature of three points: 4 area / (|ab| |bc| |ca|) [1/m], 0 for collinear ones.
double menger_curvature(const Pose2& a, const Pose2& b, const Pose2& c);

/// The cost optimize_offsets minimises, of a polyline.
double offset_path_cost(const Path& vertices, const OffsetGraphOptions& options,
                        const PoseCost& roughness);

}  // namespace uneven::backend
