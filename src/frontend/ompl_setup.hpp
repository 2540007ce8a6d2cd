#pragma once
// Private to the front-end module: what the OMPL front ends share (RRT* family with per-query
// RNGs and the grid nearest-neighbour structure, the pair's curve space and its sampler).
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "ompl_curves.hpp"
#include "ompl_sampler.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/random.hpp"
#include "uneven/mapping/pose_map.hpp"
#include "xy_grid_nn.hpp"

namespace uneven::frontend::ompl_detail {

namespace ob = ompl::base;

/// Routes OMPL's console output into the project's log (once per process).
void install_log_bridge();

constexpr double kNnCellM = 0.5;

/// Discs around the endpoints sampled like their heading lines (frontend.endpoint_bias): radius
/// in turning radii (a three-point turn spans two or three), and the largest share of the
/// sampling box they may cover to be sampled at all.
constexpr double kEndpointDiscRadii = 5.0;
constexpr double kEndpointDiscShare = 0.02;

/// RRT* and informed RRT* whose own RNG (goal biasing) is seeded per query.
/// They also use the grid nearest-neighbour structure.
template <typename Base>
class Seeded : public Base {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : Base(si) {
    this->rng_.setLocalSeed(seed);
  }
  void setup() override {
    Base::setup();
    using M = typename Base::Motion;
    auto nn = std::make_shared<XyGridNN<M*>>(
        [](M* const& m) {
          const auto* s = m->state->template as<ob::SE2StateSpace::StateType>();
          return std::make_pair(s->getX(), s->getY());
        },
        kNnCellM);
    nn->setDistanceFunction(
        [this](const M* a, const M* b) { return this->distanceFunction(a, b); });
    // Goal samples (copies of the goal state) extend from a vertex not yet tried for the goal.
    if (const auto* goal = dynamic_cast<const ob::GoalState*>(this->pdef_->getGoal().get())) {
      const ob::State* g = goal->getState();
      nn->set_once_queries([this, g](M* const& m) { return this->si_->equalStates(m->state, g); });
    }
    this->nn_ = nn;
  }
};

/// OMPL's RNG takes a non-zero 32-bit seed.
inline std::uint32_t stream_seed(std::uint64_t seed, std::uint64_t salt) {
  return static_cast<std::uint32_t>(derive_seed(seed, salt) & 0xffffffffu) | 1u;
}

/// The pair's curve space: Reeds-Shepp or Dubins curves of `radius_m`, sampled around the pair
/// (not over a field map of hundreds of metres; on the 10 m scenes the box holds the whole map).
struct CurveSpace {
  std::shared_ptr<ob::SE2StateSpace> space;
  const CurveSampler* curves = nullptr;
  const ReedsSheppSpace* reeds_shepp = nullptr;  ///< set for Reeds-Shepp curves
};
/// The sampler of the space's queries: uniform in its bounds, with the endpoint lines and discs
/// and, when given, the corridor about a guide path.
inline void install_sampler(CurveSpace& cs, const config::FrontendConfig& fc, double radius_m,
                            const Pose2& start, const Pose2& goal, std::uint64_t seed,
                            Corridor corridor) {
  const ob::RealVectorBounds& bounds = cs.space->getBounds();
  const std::uint32_t sampler_seed = stream_seed(seed, 1);
  EndpointLines lines{start, goal, fc.endpoint_bias, 3.0 * radius_m, cs.reeds_shepp != nullptr};
  // Around an endpoint that needs manoeuvres, a box of thousands of m^2 leaves a few uniform
  // samples per m^2 over the whole budget (field200's pairs 28 and 37 failed after 17 764 and
  // 33 649 iterations; with the discs their paths took 0.1 and 0.7 s). In a box of a 10 m scene
  // the disc is a fifth of the box and adds nothing but other paths (measured over three seeds:
  // 2 and 5 fewer of 600 pairs ok), so it is sampled only where it is a small part of the box.
  const double disc_m = kEndpointDiscRadii * radius_m;
  const double box_area = (bounds.high[0] - bounds.low[0]) * (bounds.high[1] - bounds.low[1]);
  if (kPi * disc_m * disc_m < kEndpointDiscShare * box_area) lines.disc_m = disc_m;
  cs.space->setStateSamplerAllocator([sampler_seed, lines, corridor](const ob::StateSpace* s) {
    return std::make_shared<SeededSe2Sampler>(s, sampler_seed, lines, corridor);
  });
}

inline CurveSpace make_curve_space(const config::FrontendConfig& fc, const mapping::GridSpec& g,
                                   double radius_m, const Pose2& start, const Pose2& goal,
                                   std::uint64_t seed) {
  CurveSpace cs;
  if (fc.state_space == config::StateSpaceKind::kReedsShepp) {
    auto rs = std::make_shared<ReedsSheppSpace>(radius_m);
    cs.curves = rs.get();
    cs.reeds_shepp = rs.get();
    cs.space = rs;
  } else {
    auto dubins = std::make_shared<DubinsSpace>(radius_m);
    cs.curves = dubins.get();
    cs.space = dubins;
  }
  const double distance = std::hypot(goal.x - start.x, goal.y - start.y);
  const double margin = fc.sampling_margin_m + 0.25 * distance;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::max(g.x_min, std::min(start.x, goal.x) - margin));
  bounds.setHigh(0, std::min(g.x_max(), std::max(start.x, goal.x) + margin));
  bounds.setLow(1, std::max(g.y_min, std::min(start.y, goal.y) - margin));
  bounds.setHigh(1, std::min(g.y_max(), std::max(start.y, goal.y) + margin));
  cs.space->setBounds(bounds);
  install_sampler(cs, fc, radius_m, start, goal, seed, {});
  return cs;
}

}  // namespace uneven::frontend::ompl_detail
