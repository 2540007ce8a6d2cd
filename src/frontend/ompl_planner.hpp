#pragma once
// Private to the front-end module: the OMPL-backed front end (its header drags in no OMPL).
#include <string>

#include "uneven/frontend/front_end.hpp"

namespace uneven::frontend {

class OmplFrontEnd : public FrontEnd {
 public:
  OmplFrontEnd(const config::FrontEndOptions& config, const mapping::TerrainMap& map);
  FrontEndResult plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const override;
  const char* name() const override;

 private:
  config::FrontEndOptions config_;
  const mapping::TerrainMap& map_;
  PoseChecker checker_;
  double radius_m_;
  double step_m_;
  std::string name_;
};

}  // namespace uneven::frontend
