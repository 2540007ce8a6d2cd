#pragma once
/// The back end's starting point from any front end's path (DESIGN.md section 3).
#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"

namespace uneven::frontend {

/// Unwraps the yaw along the path, places M + 1 x-y waypoints at equal arc length (M =
/// max(1, round(length / piece_length_m))) and yaw_pieces_per_piece * M + 1 yaw waypoints, sets
/// T0 = time_factor * length / mean_speed_mps and boundary velocities of boundary_speed_mps along
/// the start and goal headings. Precondition: at least two poses and a length > 0.
InitialGuess make_initial_guess(const Path& path, const config::BackendConfig& backend);

}  // namespace uneven::frontend
