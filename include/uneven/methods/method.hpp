#pragma once
/// Planning methods (CONTRACT.md section 13): a method turns a start-goal pair on a terrain map
/// into a path and, where it has timing, a trajectory, with its planning time split into its
/// parts. Each method is a short composition of stages that live in their own modules (a terrain
/// score beside the mapping, a search in the front end, an optimiser in the back end); the
/// pipeline checks, measures and tracks every method's output the same way.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uneven/backend/assess.hpp"
#include "uneven/backend/optimizer.hpp"
#include "uneven/config/config.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/status.hpp"
#include "uneven/core/trajectory.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/point_index.hpp"
#include "uneven/mapping/query.hpp"

namespace uneven::methods {

/// What a method produced for one pair, in the map's local frame.
struct MethodResult {
  /// The first stage that failed, else kOk, kNotConverged or kInfeasible (a trajectory beyond
  /// backend::kDenseTolerance of a limit on the dense check).
  PlanStatus status = PlanStatus::kError;
  std::string message;
  Path path;  ///< the method's geometric path (when found)
  /// An untimed output (a path without timing): its curvature, the one limit a path shows.
  struct PathCurvature {
    double length_m = 0.0, kappa_mean = 0.0, kappa_max = 0.0;  ///< kappa by arc length [1/m]
    double violation = 0.0;  ///< kappa_max / the vehicle's limit - 1, floored at 0
  };
  std::optional<PathCurvature> untimed;
  bool has_trajectory = false;           ///< a timed trajectory: kinematics, assessment, dense
  std::optional<Trajectory> trajectory;  ///< SE(2) polynomials, where the method has them
  /// Every backend::kDenseStep_s and at the end: what is checked and tracked.
  std::vector<KinematicSample> kinematics;
  backend::Assessment assessment;  ///< the dense check of `kinematics` (full terrain model)
  std::vector<backend::DenseSample> dense;
  /// Planning time [ms]: the search (front end), the trajectory generation (back end), all.
  double front_end_ms = 0.0, back_end_ms = 0.0, plan_ms = 0.0;
  // The trajectory optimiser's account, where the method has one.
  std::string solver_result;  ///< NLopt's outcome of the last solve, by NLopt's name
  int outer_iterations = 0, evaluations = 0;
  double cost_initial = 0.0, cost_final = 0.0;
  std::vector<backend::BackendResult::OuterIteration> solver_trace;
  int line_search_retries = 0;
};

/// One planning method on one map; `plan` is used by one thread at a time.
class Method {
 public:
  virtual ~Method() = default;
  /// Plans `pair` (local frame); `seed` selects the method's RNG stream for this pair. Never
  /// throws for planning outcomes.
  virtual MethodResult plan(const PosePair& pair, std::uint64_t seed) const = 0;
  virtual const char* name() const = 0;
};

/// The name of a method as the configuration and runs.csv spell it.
const char* method_name(config::MethodKind kind);

/// The method named by config.method, planning on `map` and, for the methods that read the
/// terrain cloud itself (putn), the preprocessed cloud `cloud` (both kept by reference).
std::unique_ptr<Method> make_method(const config::Config& config, const mapping::TerrainMap& map,
                                    const mapping::PointIndex* cloud = nullptr);

/// For a method whose output is time-stamped kinematics: the dense check (full terrain model, as
/// for every method) into r.assessment and r.dense, and the status kOk or kInfeasible by
/// backend::kDenseTolerance (CONTRACT.md section 13: a competitor's output is tracked either way).
void assess_output(MethodResult& r, const mapping::TerrainMap& map,
                   const config::BackEndOptions& options);

/// A path through `points` (their x, y), headings along the chords, the pair's own headings at
/// its ends, from exactly the start to exactly the goal (the first and last points are moved
/// there): what methods that search positions only report as their path.
Path path_through(const std::vector<Eigen::Vector3d>& points, const PosePair& pair);

/// Milliseconds of the steady clock since construction, for a method's time split.
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// Planar kinematics of a trajectory of 2 or more channels (x, y, ...) every `dt` seconds and at
/// the end, heading along the horizontal velocity (held, starting from `start_yaw`, where the
/// speed is below 1 mm/s), unwrapped: for methods whose trajectories have no yaw of their own.
std::vector<KinematicSample> kinematics_along_velocity(const PiecewiseQuintic& xy, double dt,
                                                       double start_yaw);

}  // namespace uneven::methods
