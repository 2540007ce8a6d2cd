// The search of Krüsi et al. (frontend/krusi_search.hpp) on OMPL: RRTConnect, then RRT* in a
// tube around its path with the density stopping rule.
#include "uneven/frontend/krusi_search.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <random>

#include "ompl_setup.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/text.hpp"

namespace og = ompl::geometric;

namespace uneven::frontend {
using namespace ompl_detail;  // NOLINT: the front end's own OMPL helpers
namespace {

/// Samples within `tube` of a path: a point uniform along its arc length, an offset uniform in
/// the disc, the path's heading there within +-0.5 rad.
class TubeSampler : public ob::StateSampler {
 public:
  TubeSampler(const ob::StateSpace* space, std::uint32_t seed, Path path, double tube)
      : ob::StateSampler(space), rng_(seed), path_(std::move(path)), tube_(tube) {
    along_.push_back(0.0);
    for (std::size_t i = 1; i < path_.size(); ++i)
      along_.push_back(along_.back() +
                       std::hypot(path_[i].x - path_[i - 1].x, path_[i].y - path_[i - 1].y));
  }
  void sampleUniform(ob::State* state) override {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double s = u(rng_) * along_.back();
    const std::size_t i = std::min<std::size_t>(
        path_.size() - 1, static_cast<std::size_t>(
                              std::lower_bound(along_.begin(), along_.end(), s) - along_.begin()));
    const double r = tube_ * std::sqrt(u(rng_)), a = kTwoPi * u(rng_);
    Pose2 p{path_[i].x + r * std::cos(a), path_[i].y + r * std::sin(a),
            wrap_angle(path_[i].yaw + (u(rng_) - 0.5))};
    const auto* bounds = space_->as<ob::SE2StateSpace>();
    const ob::RealVectorBounds& b = bounds->getBounds();
    p.x = std::clamp(p.x, b.low[0], b.high[0]);
    p.y = std::clamp(p.y, b.low[1], b.high[1]);
    set_pose(state, p);
  }
  void sampleUniformNear(ob::State* state, const ob::State* /*near*/, double /*d*/) override {
    sampleUniform(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* /*mean*/, double /*sd*/) override {
    sampleUniform(state);
  }

 private:
  std::mt19937_64 rng_;
  Path path_;
  std::vector<double> along_;
  double tube_;
};

/// RRT* whose vertex count the stopping rule reads.
class CountingRrtStar : public Seeded<og::RRTstar> {
 public:
  using Seeded<og::RRTstar>::Seeded;
  std::size_t vertices() const { return nn_ ? nn_->size() : 0; }
};

class KrusiSearch final : public FrontEnd {
 public:
  KrusiSearch(const KrusiSearchOptions& options, const mapping::TerrainMap& map)
      : options_(options),
        map_(map),
        checker_(map, options.curves.frontend.occupancy,
                 options.curves.frontend.require_standstill),
        radius_m_(turning_radius(options.curves.vehicle) *
                  options.curves.frontend.turning_radius_factor),
        step_m_(options.curves.frontend.check_step_cells * map.spec().xy_resolution) {
    install_log_bridge();
  }
  const char* name() const override { return "krusi"; }

  FrontEndResult plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const override {
    const auto t0 = std::chrono::steady_clock::now();
    FrontEndResult result = check_endpoints(checker_, start, goal);
    if (result.status != PlanStatus::kOk) return result;
    const config::FrontendConfig& fc = options_.curves.frontend;
    const CpuBudget budget(fc.time_limit_s *
                           std::max(1.0, std::hypot(goal.x - start.x, goal.y - start.y) / 20.0));

    // 1. RRTConnect on the curves, sampled as the proposed front end samples.
    CurveSpace cs = make_curve_space(fc, map_.spec(), radius_m_, start, goal, seed);
    auto si = space_information(cs, start, goal);
    auto pdef = problem(si, start, goal);
    auto connect = std::make_shared<og::RRTConnect>(si);
    connect->setRange(fc.range_m);
    connect->setProblemDefinition(pdef);
    connect->setup();
    long long iterations = 0;
    bool timed_out = false;
    ob::PlannerTerminationCondition connect_ptc([&] {
      if ((++iterations & 63) == 0 && budget.exhausted()) timed_out = true;
      return timed_out || iterations >= options_.connect_iterations;
    });
    const ob::PlannerStatus ps = connect->solve(connect_ptc);
    if (ps != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      result.status = timed_out ? PlanStatus::kTimeout : PlanStatus::kNoPath;
      result.message =
          "krusi: RRTConnect found no path in " + std::to_string(iterations) + " iterations";
      result.iterations = iterations;
      result.time_ms = elapsed_ms(t0);
      return result;
    }
    result.first_solution_ms = elapsed_ms(t0);
    const Path first = densify(*cs.curves, pdef, start, goal);

    // 2. RRT* around the first path; the density rule stops it.
    CurveSpace tube = make_curve_space(fc, map_.spec(), radius_m_, start, goal, seed);
    const std::uint32_t tube_seed = stream_seed(seed, 3);
    const double tube_m = options_.tube_m;
    tube.space->setStateSamplerAllocator([tube_seed, first, tube_m](const ob::StateSpace* s) {
      return std::make_shared<TubeSampler>(s, tube_seed, first, tube_m);
    });
    auto si2 = space_information(tube, start, goal);
    auto pdef2 = problem(si2, start, goal);
    auto star = std::make_shared<CountingRrtStar>(si2, stream_seed(seed, 2));
    star->setRange(fc.range_m);
    star->setGoalBias(fc.goal_bias);
    star->setRewireFactor(fc.rewire_factor);
    star->setNewStateRejection(true);
    star->setProblemDefinition(pdef2);
    star->setup();
    std::deque<std::size_t> window;
    long long star_iterations = 0;
    ob::PlannerTerminationCondition star_ptc([&] {
      ++star_iterations;
      window.push_back(star->vertices());
      if (static_cast<int>(window.size()) > options_.density_window) window.pop_front();
      const bool stalled =
          static_cast<int>(window.size()) == options_.density_window &&
          std::isfinite(star->bestCost().value()) &&
          static_cast<double>(window.back() - window.front()) / options_.density_window <
              options_.density_threshold;
      if ((star_iterations & 63) == 0 && budget.exhausted()) return true;
      return stalled || star_iterations >= options_.max_iterations;
    });
    star->solve(star_ptc);
    result.iterations = iterations + star_iterations;
    Path path = first;
    if (pdef2->hasExactSolution()) {
      const Path refined = densify(*tube.curves, pdef2, start, goal);
      if (path_length(refined) < path_length(first)) path = refined;
    }
    result.status = PlanStatus::kOk;
    result.length_m = path_length(path);
    result.path = std::move(path);
    result.time_ms = elapsed_ms(t0);
    return result;
  }

 private:
  std::shared_ptr<ob::SpaceInformation> space_information(const CurveSpace& cs, const Pose2& start,
                                                          const Pose2& goal) const {
    auto si = std::make_shared<ob::SpaceInformation>(cs.space);
    const PoseChecker& checker = checker_;
    si->setStateValidityChecker([&checker](const ob::State* st) {
      const Pose2 p = pose_of(st);
      return checker.valid(p.x, p.y, p.yaw);
    });
    si->setMotionValidator(std::make_shared<CurveValidator>(si, *cs.curves, checker_, radius_m_,
                                                            step_m_, start, goal));
    si->setStateValidityCheckingResolution(step_m_ / cs.space->getMaximumExtent());
    si->setup();
    return si;
  }
  static ob::ProblemDefinitionPtr problem(const std::shared_ptr<ob::SpaceInformation>& si,
                                          const Pose2& start, const Pose2& goal) {
    ob::ScopedState<ob::SE2StateSpace> s(si->getStateSpace()), g(si->getStateSpace());
    set_pose(s.get(), {start.x, start.y, wrap_angle(start.yaw)});
    set_pose(g.get(), {goal.x, goal.y, wrap_angle(goal.yaw)});
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(s, g, 1e-9);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    return pdef;
  }
  /// The solution's curves, densely, from exactly the start to exactly the goal.
  Path densify(const CurveSampler& curves, const ob::ProblemDefinitionPtr& pdef, const Pose2& start,
               const Pose2& goal) const {
    const auto& states = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    Path path{pose_of(states.front())};
    std::vector<CurvePoint> points;
    for (std::size_t k = 0; k + 1 < states.size(); ++k) {
      curves.sample(pose_of(states[k]), pose_of(states[k + 1]), step_m_, points);
      for (const CurvePoint& p : points) path.push_back(p.pose);
    }
    path.front() = {start.x, start.y, wrap_angle(start.yaw)};
    path.back() = {goal.x, goal.y, wrap_angle(goal.yaw)};
    return path;
  }

  KrusiSearchOptions options_;
  const mapping::TerrainMap& map_;
  PoseChecker checker_;
  double radius_m_, step_m_;
};

}  // namespace

std::unique_ptr<FrontEnd> make_krusi_search(const KrusiSearchOptions& options,
                                            const mapping::TerrainMap& map) {
  return std::make_unique<KrusiSearch>(options, map);
}

}  // namespace uneven::frontend
