#pragma once
// Private to the front-end module.
#include "uneven/frontend/front_end.hpp"

namespace uneven::frontend {

class HybridAStar : public FrontEnd {
 public:
  HybridAStar(const config::FrontEndOptions& config, const mapping::TerrainMap& map);
  FrontEndResult plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const override;
  const char* name() const override { return "hybrid_astar"; }

 private:
  config::FrontEndOptions config_;
  const mapping::TerrainMap& map_;
  PoseChecker checker_;
  double radius_m_;
  double step_m_;
};

}  // namespace uneven::frontend
