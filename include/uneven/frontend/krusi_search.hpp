#pragma once
/// The search of Krüsi et al., "Driving on Point Clouds" (J. Field Robotics 2017;
/// COMPETITORS.md section 3): a bidirectional RRT (OMPL's RRTConnect) for a first path, then
/// RRT* grown around it (samples within `tube_m` of the first path, new states that cannot
/// improve the best path rejected) on the same curvature-limited curves and pose validity as
/// the proposed front end, stopped when the tree's growth stalls (a moving average of new
/// vertices per iteration below `density_threshold`) or at `max_iterations`. OMPL stays in the
/// module's .cpp files.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/frontend/front_end.hpp"

namespace uneven::frontend {

struct KrusiSearchOptions {
  config::FrontEndOptions curves;       ///< curve space, check step, range, goal bias, budgets
  long long connect_iterations = 5000;  ///< RRTConnect iterations before "no path"
  long long max_iterations = 5000;      ///< RRT* iterations at most
  double tube_m = 1.0;                  ///< RRT* samples lie within this of the first path [m]
  int density_window = 100;             ///< iterations of the moving average [-]
  double density_threshold = 0.05;      ///< stop below this many new vertices per iteration [-]
};

std::unique_ptr<FrontEnd> make_krusi_search(const KrusiSearchOptions& options,
                                            const mapping::TerrainMap& map);

}  // namespace uneven::frontend
