#pragma once
// Private to the front-end module: the OMPL-backed front end (its header drags in no OMPL).
#include <string>
#include <vector>

#include "uneven/frontend/front_end.hpp"

namespace uneven::frontend {

class OmplFrontEnd : public FrontEnd {
 public:
  OmplFrontEnd(const config::FrontEndOptions& config, const mapping::TerrainMap& map);
  FrontEndResult plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const override;
  const char* name() const override;

 private:
  /// A tree between two poses of the guide chain (a manoeuvre where curves along the guide do
  /// not reach): its poses after `from` up to `to`, or empty. Stops are judged as in the pair
  /// from `pair_start` to `pair_goal`. Adds its iterations to `iterations`.
  std::vector<Pose2> local_tree(const Pose2& from, const Pose2& to, const Pose2& pair_start,
                                const Pose2& pair_goal, std::uint64_t seed,
                                long long& iterations) const;

  config::FrontEndOptions config_;
  const mapping::TerrainMap& map_;
  PoseChecker checker_;
  double radius_m_;
  double step_m_;
  std::string name_;
};

}  // namespace uneven::frontend
