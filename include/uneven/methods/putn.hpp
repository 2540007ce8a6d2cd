#pragma once
/// The method `putn`: Jian et al., "PUTN: A Plane-fitting based Uneven Terrain Navigation
/// Framework" (IROS 2022; COMPETITORS.md section 1): PF-RRT* on a voxel grid of the cloud with
/// the plane-fit traversability tau (mapping::VoxelGrid, frontend::pf_rrt_star), the GPR of tau
/// along the path (backend::gpr_predict; like their released NMPC, whose weights for it are 0,
/// the trajectory does not use it), and the NMPC rolled forward along the path on a car-like
/// model with the slope factors (backend::nmpc_rollout), which yields the timed trajectory.
#include <memory>

#include "uneven/config/config.hpp"
#include "uneven/mapping/point_index.hpp"
#include "uneven/mapping/query.hpp"
#include "uneven/methods/method.hpp"

namespace uneven::methods {

/// Throws InputError when `cloud` is null (PUTN plans on the cloud itself).
std::unique_ptr<Method> make_putn(const config::Config& config, const mapping::TerrainMap& map,
                                  const mapping::PointIndex* cloud);

}  // namespace uneven::methods
