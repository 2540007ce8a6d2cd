#pragma once
/// The back end's starting point from any front end's path (DESIGN.md section 3).
#include "uneven/config/config.hpp"
#include "uneven/core/path.hpp"

namespace uneven::frontend {

/// Unwraps the yaw along the path, places M + 1 x-y waypoints at equal arc length (M =
/// max(3, round(length / piece_length_m))) and yaw_pieces_per_piece * M + 1 yaw waypoints, sets
/// T0 = time_factor * length / mean_speed_mps and boundary velocities of boundary_speed_mps along
/// the start and goal headings. Precondition: at least two poses and a length > 0.
InitialGuess make_initial_guess(const Path& path, const config::BackendConfig& backend);

/// One initial guess per direction of travel (split_at_cusps), in order. A reverse segment's
/// boundary velocities point against the heading; at a cusp the robot stops (zero velocity at
/// both sides), so the segments' trajectories join with continuous position, yaw and velocity.
/// A segment that stops gets at least the rest-to-rest minimum-jerk time at half of
/// limits.a_lon_mps2, sqrt(5.77 L / (a_lon / 2)): the mean-speed rule alone would ask 30 m/s^2 of
/// a 3 cm manoeuvre, a start L-BFGS cannot leave. A forward-only path gives the single guess of
/// make_initial_guess.
std::vector<InitialGuess> make_initial_guesses(const Path& path,
                                               const config::BackendConfig& backend,
                                               const config::LimitsConfig& limits);

}  // namespace uneven::frontend
