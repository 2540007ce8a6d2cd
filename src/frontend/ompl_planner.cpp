// OMPL front ends: RRT*, informed RRT* and BIT* on the Dubins or the Reeds-Shepp state space,
// with validity from the pose map. OMPL stays in this file and its private headers
// (ompl_curves.hpp, ompl_sampler.hpp, xy_grid_nn.hpp).
#include "ompl_planner.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>

#include "guide_chain.hpp"
#include "ompl_curves.hpp"
#include "ompl_sampler.hpp"
#include "ompl_setup.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"
#include "xy_grid_nn.hpp"
#include "xy_guide.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace uneven::frontend {
using namespace ompl_detail;  // NOLINT: the front end's own OMPL helpers
namespace {

/// OMPL's console output goes into the project's log: its information and warnings (e.g. the
/// expected note that Dubins distances are asymmetric) at debug level, its errors as warnings.
class LogBridge : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* filename,
           int line) override {
    (void)filename;
    (void)line;
    if (level >= ompl::msg::LOG_ERROR) {
      uneven::log::warn("ompl: " + text);
    } else {
      uneven::log::debug("ompl: " + text);
    }
  }
};

}  // namespace

void ompl_detail::install_log_bridge() {
  static std::once_flag once;
  std::call_once(once, [] {
    static LogBridge bridge;
    ompl::msg::useOutputHandler(&bridge);
    ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);
    // Informed RRT* and BIT* draw from samplers whose RNGs OMPL seeds from its global seed: fix it
    // so that a single-threaded run repeats itself. (RRT* does not depend on it: its sampler and
    // RNG are seeded per query.)
    ompl::RNG::setSeed(1);
  });
}

namespace {

/// The configuration's own word for frontend.planner ("rrtstar", ...), from the schema.
std::string planner_word(const config::FrontendConfig& frontend) {
  config::Config c;
  c.frontend = frontend;
  return config::value_text(c, "frontend.planner");
}

}  // namespace

OmplFrontEnd::OmplFrontEnd(const config::FrontEndOptions& config, const mapping::TerrainMap& map)
    : config_(config),
      map_(map),
      checker_(map, config.frontend.occupancy, config.frontend.require_standstill),
      radius_m_(turning_radius(config.vehicle) * config.frontend.turning_radius_factor),
      step_m_(config.frontend.check_step_cells * map.spec().xy_resolution),
      name_(planner_word(config.frontend)) {
  install_log_bridge();
}

const char* OmplFrontEnd::name() const { return name_.c_str(); }

namespace {

/// The guide chain's stations along the guide and its longest join [m] (issue 32): half a metre
/// lets a join round a corner of the lattice path; 12 m spans most of a field's straight runs
/// in one curve, which the shortcut then lengthens where it can.
constexpr double kChainStationM = 0.5;
constexpr double kChainLookM = 12.0;
/// A chain's local tree: its iteration budget, max(kRepairMinIterations, kRepairIterationsPerM x
/// the distance it spans) (a manoeuvre of a few metres, not a search of the whole box).
constexpr int kRepairMinIterations = 1000;
constexpr double kRepairIterationsPerM = 300.0;

/// Grows the configured tree until its first solution plus frontend.refine_iterations, the
/// iteration budget (growing with the distance) or the CPU-time safety net. Fills the result's
/// iterations and first-solution time; on failure also its status and message. `no_path_reason`,
/// when set, is asked once, when a tenth of the budget (kPocketTestDivisor) has gone
/// without a solution: a non-empty answer ends the search as no_path. `start_guide`, when set,
/// is called once when `guide_share` of the budget has gone without a solution; a true answer
/// ends the search (the caller found a path another way; the result says no_path).
std::vector<const ob::State*> grow_tree(
    const config::FrontendConfig& fc, const char* name, const ob::SpaceInformationPtr& si,
    const ob::ProblemDefinitionPtr& pdef, std::uint64_t seed, double distance,
    std::chrono::steady_clock::time_point t0, const std::function<std::string()>& no_path_reason,
    double guide_share, const std::function<bool()>& start_guide, FrontEndResult& result) {
  ob::PlannerPtr planner;
  std::function<bool()> has_solution;  // RRT* and BIT* report solutions to pdef only at the end
  const std::uint32_t planner_seed = stream_seed(seed, 2);
  auto rrt_family = [&](auto p) {
    p->setRange(fc.range_m);
    p->setGoalBias(fc.goal_bias);
    p->setRewireFactor(fc.rewire_factor);
    has_solution = [p] { return std::isfinite(p->bestCost().value()); };
    planner = p;
  };
  if (fc.planner == config::FrontEndKind::kInformedRrtStar) {
    rrt_family(std::make_shared<Seeded<og::InformedRRTstar>>(si, planner_seed));
  } else if (fc.planner == config::FrontEndKind::kBitStar) {
    auto p = std::make_shared<og::BITstar>(si, "kBITstar");
    has_solution = [p] { return std::isfinite(p->bestCost().value()); };
    planner = p;
  } else {
    rrt_family(std::make_shared<Seeded<og::RRTstar>>(si, planner_seed));
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  // Iteration budgets decide the result; the wall clock is only a safety net.
  const long long max_iterations =
      std::max<long long>(fc.max_iterations, std::llround(fc.iterations_per_m * distance));
  long long iterations = 0, first_iteration = -1;
  double first_ms = 0.0;
  bool timed_out = false;
  const long long ask_at = std::max<long long>(1, max_iterations / kPocketTestDivisor);
  const long long guide_at =
      std::max<long long>(1, std::llround(guide_share * static_cast<double>(max_iterations)));
  std::string reason;
  // CPU time: machine load cannot change a status. Like the iteration budget, the safety net
  // grows with the pair (per 20 m of start-goal distance, never less than time_limit_s).
  const double time_limit_s = fc.time_limit_s * std::max(1.0, distance / 20.0);
  const CpuBudget budget(time_limit_s);
  ob::PlannerTerminationCondition ptc([&] {
    ++iterations;
    if (first_iteration < 0 && has_solution()) {
      first_iteration = iterations;
      first_ms = elapsed_ms(t0);
    }
    if (first_iteration >= 0 && iterations - first_iteration >= fc.refine_iterations) return true;
    if (iterations >= max_iterations) return true;
    if (iterations == guide_at && first_iteration < 0 && start_guide && start_guide()) return true;
    if (iterations == ask_at && first_iteration < 0 && no_path_reason) {
      reason = no_path_reason();
      if (!reason.empty()) return true;
    }
    if ((iterations & 63) == 0 && budget.exhausted()) {
      timed_out = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus ps = planner->solve(ptc);
  result.iterations += iterations;  // after any guide chain's local trees
  result.first_solution_ms = first_ms;
  if (ps != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    result.status = timed_out ? PlanStatus::kTimeout : PlanStatus::kNoPath;
    result.message = std::string(name) + ": no path after " + std::to_string(iterations) +
                     " iterations" +
                     (timed_out ? " (CPU time limit " + format_double(time_limit_s) + " s)" : "") +
                     (reason.empty() ? "" : ": " + reason);
    return {};
  }
  const auto& solution = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
  return {solution.begin(), solution.end()};
}

/// Greedy shortcutting: from each kept state, jump to the farthest state the curve reaches
/// validly. Deterministic, and never longer (Dubins and Reeds-Shepp curves are the shortest);
/// with a reverse penalty (`weighted`) a shortcut must also not cost more than what it skips.
std::vector<const ob::State*> shortcut(const std::vector<const ob::State*>& states,
                                       const ob::SpaceInformation& si,
                                       const ob::OptimizationObjective& objective, bool weighted) {
  // Cost along the solution up to each state, so a shortcut compares with one subtraction.
  std::vector<double> along(states.size(), 0.0);
  if (weighted)
    for (std::size_t k = 1; k < states.size(); ++k)
      along[k] = along[k - 1] + objective.motionCost(states[k - 1], states[k]).value();
  auto not_costlier = [&](std::size_t a, std::size_t b) {
    if (!weighted) return true;  // plain length: the curve is never longer
    return objective.motionCost(states[a], states[b]).value() <= along[b] - along[a] + 1e-9;
  };
  std::vector<const ob::State*> kept{states.front()};
  std::size_t i = 0;
  while (i + 1 < states.size()) {
    std::size_t j = states.size() - 1;
    while (j > i + 1 && !(not_costlier(i, j) && si.checkMotion(states[i], states[j]))) --j;
    kept.push_back(states[j]);
    i = j;
  }
  return kept;
}

/// One OMPL query on a curve space: validity from the checker, motions checked along the curves
/// with the stop rules of the whole pair (`pair_start`, `pair_goal`), and the objective.
struct Query {
  Query(const CurveSpace& cs, const config::FrontendConfig& fc, const PoseChecker& checker,
        double radius_m, double step_m, const Pose2& from, const Pose2& to, const Pose2& pair_start,
        const Pose2& pair_goal)
      : si(std::make_shared<ob::SpaceInformation>(cs.space)), s(cs.space), gl(cs.space) {
    si->setStateValidityChecker([&checker](const ob::State* st) {
      const auto* p = st->as<ob::SE2StateSpace::StateType>();
      return checker.valid(p->getX(), p->getY(), p->getYaw());
    });
    set_pose(s.get(), from);
    set_pose(gl.get(), to);
    // Motions are checked every step_m along the curve (a fraction of a grid cell).
    si->setMotionValidator(std::make_shared<CurveValidator>(si, *cs.curves, checker, radius_m,
                                                            step_m, pair_start, pair_goal));
    si->setStateValidityCheckingResolution(step_m / cs.space->getMaximumExtent());
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    // A tiny threshold: a solution ends exactly at the goal state (sampled by goal biasing).
    pdef->setStartAndGoalStates(s, gl, 1e-9);
    weighted = cs.reeds_shepp && fc.reverse_penalty != 1.0;
    if (weighted)
      objective = std::make_shared<ReverseWeightedLength>(si, *cs.reeds_shepp, fc.reverse_penalty);
    else
      objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    pdef->setOptimizationObjective(objective);
  }
  bool joinable(const Pose2& p, const Pose2& q) const {
    ob::ScopedState<ob::SE2StateSpace> a(si->getStateSpace()), b(si->getStateSpace());
    set_pose(a.get(), p);
    set_pose(b.get(), q);
    return si->checkMotion(a.get(), b.get());
  }
  ob::SpaceInformationPtr si;
  ob::ScopedState<ob::SE2StateSpace> s, gl;
  ob::ProblemDefinitionPtr pdef;
  ob::OptimizationObjectivePtr objective;
  bool weighted = false;
};

}  // namespace

std::vector<Pose2> OmplFrontEnd::local_tree(const Pose2& from, const Pose2& to,
                                            const Pose2& pair_start, const Pose2& pair_goal,
                                            std::uint64_t seed, long long& iterations) const {
  // A small budget: a repair that fails costs little, and the chain asks for another one.
  config::FrontendConfig fc = config_.frontend;
  fc.max_iterations = kRepairMinIterations;
  fc.iterations_per_m = kRepairIterationsPerM;
  const CurveSpace cs = make_curve_space(fc, map_.spec(), radius_m_, from, to, seed);
  const Query q(cs, fc, checker_, radius_m_, step_m_, from, to, pair_start, pair_goal);
  FrontEndResult tree;
  std::vector<const ob::State*> states =
      grow_tree(fc, name(), q.si, q.pdef, seed, std::hypot(to.x - from.x, to.y - from.y),
                std::chrono::steady_clock::now(), {}, 0.0, {}, tree);
  iterations += tree.iterations;
  if (states.empty()) return {};
  if (fc.simplify) states = shortcut(states, *q.si, *q.objective, q.weighted);
  std::vector<Pose2> out;
  for (std::size_t k = 1; k + 1 < states.size(); ++k) out.push_back(pose_of(states[k]));
  out.push_back(to);
  return out;
}

FrontEndResult OmplFrontEnd::plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const {
  const auto t0 = std::chrono::steady_clock::now();
  FrontEndResult result = check_endpoints(checker_, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  const auto& fc = config_.frontend;
  CurveSpace cs = make_curve_space(fc, map_.spec(), radius_m_, start, goal, seed);
  // Far apart on a field, the passages between obstacles can be a small part of the box (issue
  // 32): the xy shortest path (the guide) knows them. It is computed once the tree has gone
  // guide_after of its budget without a solution (at once with 0). With frontend.guide_chain,
  // curves are then joined along it, with small trees only where they do not reach; the tree
  // goes on only where that fails, drawing a share of its samples about the guide.
  const double pair_distance = std::hypot(goal.x - start.x, goal.y - start.y);
  const bool may_guide = fc.guide_bias > 0.0 && pair_distance >= fc.guide_min_distance_m;
  auto guide_points = std::make_shared<std::vector<std::array<double, 2>>>();
  if (may_guide) {
    Corridor corridor;
    corridor.points = guide_points;
    corridor.probability = fc.guide_bias;
    corridor.width_m = fc.guide_width_m;
    install_sampler(cs, fc, radius_m_, start, goal, seed, corridor);
  }
  const auto guide = [&] {
    const auto t_guide = std::chrono::steady_clock::now();
    const ob::RealVectorBounds& b = cs.space->getBounds();
    const std::array<double, 4> box{b.low[0], b.high[0], b.low[1], b.high[1]};
    // Over cells free along the move first: poses on that guide are mostly valid, which the
    // chain needs and the corridor likes; where none exists, over cells free at some heading.
    // A node is tested on its own cell's values (cell_valid), not interpolated over eight: on a
    // cold tiled map that fits an eighth of the cells. field-mountain: a fifth less plan time, the
    // same success; the chain checks every pose it keeps with valid() anyway.
    const long long unlimited = std::numeric_limits<long long>::max();
    XyGuide g =
        xy_guide(map_, start, goal, box, fc.guide_step_m, unlimited, GuideRule::kAlongMotion,
                 [this](const Pose2& p) { return checker_.cell_valid(p.x, p.y, p.yaw); });
    if (g.points.empty()) {
      const long long along_expansions = g.expansions;
      g = xy_guide(map_, start, goal, box, fc.guide_step_m, unlimited, GuideRule::kSomeYaw);
      g.expansions += along_expansions;
    }
    log::debug(printf_text("%s: xy guide of %zu points in %lld expansions, %.1f ms", name(),
                           g.points.size(), g.expansions, elapsed_ms(t_guide)));
    *guide_points = std::move(g.points);
    return !guide_points->empty();
  };
  const bool chain = may_guide && fc.guide_chain;
  bool guided = may_guide && fc.guide_after == 0.0 && guide();
  const std::shared_ptr<ob::SE2StateSpace>& space = cs.space;
  const Pose2 pair_start{start.x, start.y, wrap_angle(start.yaw)};
  const Pose2 pair_goal{goal.x, goal.y, wrap_angle(goal.yaw)};
  const Query query(cs, fc, checker_, radius_m_, step_m_, pair_start, pair_goal, pair_start,
                    pair_goal);
  const ob::SpaceInformationPtr& si = query.si;
  const ob::ProblemDefinitionPtr& pdef = query.pdef;
  const ob::OptimizationObjectivePtr& objective = query.objective;
  const bool weighted = query.weighted;
  const ob::ScopedState<ob::SE2StateSpace>&s = query.s, &gl = query.gl;

  // The shortest curve from start to goal is the optimal path whenever it is valid (with the
  // plain length objective): then no tree is grown (frontend.direct_curve).
  std::vector<const ob::State*> states;
  const bool direct = fc.direct_curve && !weighted && si->checkMotion(s.get(), gl.get());
  std::vector<ob::ScopedState<ob::SE2StateSpace>> chained;  // owns the chain's states
  std::vector<const ob::State*> chain_states;
  long long chain_iterations = 0;  // the chain's local trees'
  // Curves joined along the guide; true when they reach the goal (chain_states holds them).
  const auto try_chain = [&] {
    const auto t_chain = std::chrono::steady_clock::now();
    long long repair = 0;
    double repair_ms = 0.0;
    const GuideChain gc = chain_along_guide(
        *guide_points, pair_start, pair_goal, kChainStationM, kChainLookM,
        [&](const Pose2& p) { return checker_.valid(p.x, p.y, p.yaw); },
        [&](const Pose2& p, const Pose2& q) { return query.joinable(p, q); },
        [&](const Pose2& p, const Pose2& q) {
          const auto t_repair = std::chrono::steady_clock::now();
          std::vector<Pose2> way = local_tree(p, q, pair_start, pair_goal,
                                              derive_seed(seed, 100 + repair++), chain_iterations);
          repair_ms += elapsed_ms(t_repair);
          return way;
        });
    log::debug(printf_text(
        "%s: guide chain of %zu poses in %lld joins and %d + %d failed local trees, %.1f ms "
        "(%.1f ms in the trees)%s",
        name(), gc.poses.size(), gc.joins_tried, gc.repairs, gc.repairs_failed, elapsed_ms(t_chain),
        repair_ms,
        gc.poses.empty() ? printf_text(" (no way on at %.1f m along the guide: the tree searches)",
                                       gc.stuck_at_m)
                               .c_str()
                         : ""));
    for (const Pose2& p : gc.poses) {
      chained.emplace_back(space);
      set_pose(chained.back().get(), p);
    }
    // The exact endpoint states, as the tree's solution has them.
    for (std::size_t k = 0; k < chained.size(); ++k)
      chain_states.push_back(k == 0                    ? s.get()
                             : k + 1 == chained.size() ? gl.get()
                                                       : chained[k].get());
    return !chain_states.empty();
  };
  bool chained_path = !direct && guided && chain && try_chain();
  if (chained_path) result.first_solution_ms = elapsed_ms(t0);
  // Without the guide yet: once guide_after of the tree's budget went without a solution.
  const std::function<bool()> start_guide = [&] {
    if (!may_guide || fc.guide_after == 0.0) return false;
    guided = guide();
    chained_path = guided && chain && try_chain();
    return chained_path;
  };
  if (direct) {
    states = {s.get(), gl.get()};
    result.iterations = 0;
    result.first_solution_ms = elapsed_ms(t0);
  } else if (chained_path) {
    states = chain_states;
    result.iterations = chain_iterations;
  } else {
    const double distance = std::hypot(goal.x - start.x, goal.y - start.y);
    // A pair that has not met by a tenth of its budget is tested for an endpoint in a closed
    // pocket (on a tiled map, which labels no regions: check_endpoints could not tell).
    const std::function<std::string()> no_path_reason = [&]() -> std::string {
      // A guide joins them over the cells the pocket test floods: no pocket to find.
      if (guided) return {};
      const auto t_ask = std::chrono::steady_clock::now();
      std::string why = closed_pocket_reason(map_, start, goal);
      if (map_.tiles())
        log::debug(printf_text("%s: closed-pocket test (a tenth into the budget) in %.1f ms: %s",
                               name(), elapsed_ms(t_ask),
                               why.empty() ? "none found" : why.c_str()));
      return why;
    };
    result.iterations = 0;
    states = grow_tree(fc, name(), si, pdef, seed, distance, t0, no_path_reason, fc.guide_after,
                       start_guide, result);
    result.iterations += chain_iterations;  // a failed chain's trees count too
    if (chained_path) {  // found once the tree had gone guide_after of its budget
      states = chain_states;
      result.status = PlanStatus::kOk;
      result.message.clear();
      result.first_solution_ms = elapsed_ms(t0);
    } else if (states.empty()) {
      result.time_ms = elapsed_ms(t0);
      return result;
    }
  }
  if (!direct && fc.simplify) states = shortcut(states, *si, *objective, weighted);
  // Densify along the curves (cusps included), ending exactly at the goal.
  Path path{pose_of(states.front())};
  std::vector<CurvePoint> points;
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    length += cs.curves->sample(pose_of(states[k]), pose_of(states[k + 1]), step_m_, points);
    for (const CurvePoint& p : points) path.push_back(p.pose);
  }
  path.front() = {start.x, start.y, wrap_angle(start.yaw)};
  path.back() = {goal.x, goal.y, wrap_angle(goal.yaw)};
  result.status = PlanStatus::kOk;
  result.path = std::move(path);
  result.length_m = length;
  result.time_ms = elapsed_ms(t0);
  return result;
}

}  // namespace uneven::frontend
