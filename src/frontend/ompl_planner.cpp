// OMPL front ends: RRT*, informed RRT* and BIT* on the Dubins or the Reeds-Shepp state space,
// with validity from the pose map. Every OMPL type stays in this file.
#include "ompl_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <mutex>
#include <queue>
#include <unordered_map>

#include "uneven/core/clock.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/frontend/dubins.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace uneven::frontend {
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

void install_log_bridge() {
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

/// Uniform SE(2) sampling from an RNG seeded per query, so results do not depend on the order in
/// which threads create OMPL objects (CONTRACT.md section 9).
/// Where the uniform sampler also draws poses: the straight lines through the start and the
/// goal along their headings (a car leaves its start and reaches its goal along them; near the
/// border or between steep slopes nearly nothing else connects, and a uniform sample rarely
/// falls there).
struct EndpointLines {
  Pose2 start, goal;
  double probability = 0.0;  ///< of a sample on one of the lines instead of a uniform one
  double length_m = 0.0;     ///< how far along the line from the endpoint
  bool reverse =
      false;  ///< lines on both sides (Reeds-Shepp), else only where a forward car drives
};

class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, std::uint32_t seed, const EndpointLines& lines = {})
      : ob::StateSampler(space), lines_(lines) {
    rng_.setLocalSeed(seed);
    const auto* se2 = space->as<ob::SE2StateSpace>();
    bounds_ = se2->getBounds();
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    if (lines_.probability > 0.0 && rng_.uniform01() < lines_.probability) {
      // Start: ahead of it (behind too when reversing); goal: behind it (ahead too).
      const bool at_goal = rng_.uniform01() < 0.5;
      const Pose2& e = at_goal ? lines_.goal : lines_.start;
      double d = rng_.uniformReal(0.0, lines_.length_m) * (at_goal ? -1.0 : 1.0);
      if (lines_.reverse && rng_.uniform01() < 0.5) d = -d;
      s->setXY(clampx(e.x + d * std::cos(e.yaw), 0), clampx(e.y + d * std::sin(e.yaw), 1));
      s->setYaw(wrap_angle(e.yaw));
      return;
    }
    s->setXY(rng_.uniformReal(bounds_.low[0], bounds_.high[0]),
             rng_.uniformReal(bounds_.low[1], bounds_.high[1]));
    s->setYaw(rng_.uniformReal(-kPi, kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    s->setXY(clampx(n->getX() + rng_.uniformReal(-distance, distance), 0),
             clampx(n->getY() + rng_.uniformReal(-distance, distance), 1));
    s->setYaw(wrap_angle(n->getYaw() + rng_.uniformReal(-distance, distance)));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double sd) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    s->setXY(clampx(rng_.gaussian(m->getX(), sd), 0), clampx(rng_.gaussian(m->getY(), sd), 1));
    s->setYaw(wrap_angle(rng_.gaussian(m->getYaw(), sd)));
  }

 private:
  EndpointLines lines_;
  double clampx(double v, int axis) const {
    return std::min(std::max(v, bounds_.low[axis]), bounds_.high[axis]);
  }
  ob::RealVectorBounds bounds_{2};
};

Pose2 pose_of(const ob::State* st) {
  const auto* s = st->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void set_pose(ob::State* st, const Pose2& p) {
  auto* s = st->as<ob::SE2StateSpace::StateType>();
  s->setXY(p.x, p.y);
  s->setYaw(p.yaw);
}

/// A pose on a curve, its arc length from the curve's start [m], and whether the driving
/// direction changes there.
struct CurvePoint {
  Pose2 pose;
  double s;
  bool cusp = false;
};

/// What validation and densification need from a state space of bounded-curvature curves.
class CurveSampler {
 public:
  virtual ~CurveSampler() = default;
  /// Poses along the curve from a to b at most `step` apart along it: after a, ending exactly at b,
  /// with every cusp (a change of driving direction) as a sample of its own, so that straight
  /// interpolation between neighbours never crosses one. Returns the curve's length [m].
  virtual double sample(const Pose2& a, const Pose2& b, double step,
                        std::vector<CurvePoint>& out) const = 0;
};

/// RRT* asks for the same curve distance several times in one iteration (nearest to the sample,
/// then the sample's neighbours, then their motion costs), and a Reeds-Shepp distance costs
/// about 4 us (OMPL evaluates all 48 words). A direct-mapped memo keyed by the exact pose values,
/// so results are the same as without it. One per state space, which serves one planner on one
/// thread. (Our Dubins distance is cheap enough: the memo measured no gain there.)
class DistanceMemo {
 public:
  template <typename Compute>
  double get(const ob::State* a, const ob::State* b, Compute compute) const {
    const auto* sa = a->as<ob::SE2StateSpace::StateType>();
    const auto* sb = b->as<ob::SE2StateSpace::StateType>();
    const std::array<double, 6> key{sa->getX(), sa->getY(), sa->getYaw(),
                                    sb->getX(), sb->getY(), sb->getYaw()};
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (double v : key) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 0xBF58476D1CE4E5B9ULL;
      h ^= h >> 31;
    }
    Entry& e = entries_[h & (kSize - 1)];
    if (!(e.valid && e.key == key)) {
      e.key = key;
      e.distance = compute();
      e.valid = true;
    }
    return e.distance;
  }

 private:
  struct Entry {
    std::array<double, 6> key;
    double distance = 0.0;
    bool valid = false;
  };
  static constexpr std::size_t kSize = 4096;  // a power of two
  mutable std::vector<Entry> entries_ = std::vector<Entry>(kSize);
};

/// SE(2) with Dubins distances and interpolation along Dubins curves (our DubinsPath).
class DubinsSpace : public ob::SE2StateSpace, public CurveSampler {
 public:
  explicit DubinsSpace(double radius) : radius_(radius) { setName("UnevenDubins" + getName()); }
  double distance(const ob::State* a, const ob::State* b) const override {
    return DubinsPath(pose_of(a), pose_of(b), radius_).length();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    const DubinsPath path(pose_of(from), pose_of(to), radius_);
    set_pose(state, path.at(t * path.length()));
  }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  void sanityChecks() const override {
    const int flags = ~(STATESPACE_INTERPOLATION | STATESPACE_TRIANGLE_INEQUALITY |
                        STATESPACE_DISTANCE_BOUND | STATESPACE_DISTANCE_SYMMETRIC);
    StateSpace::sanityChecks(std::numeric_limits<double>::epsilon(),
                             std::numeric_limits<float>::epsilon(), flags);
  }
  double sample(const Pose2& a, const Pose2& b, double step,
                std::vector<CurvePoint>& out) const override {
    out.clear();
    const DubinsPath path(a, b, radius_);
    const double len = path.length();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i < n; ++i) out.push_back({path.at(len * i / n), len * i / n});
    out.push_back({b, len});
    return len;
  }

 private:
  double radius_;
};

/// OMPL's Reeds-Shepp space (forward and reverse; its curves were checked against their end
/// poses on 3 million random pairs, exact to 2e-14), sampled segment by segment so that each
/// cusp is a sample, with memoised distances.
class ReedsSheppSpace : public ob::ReedsSheppStateSpace, public CurveSampler {
 public:
  explicit ReedsSheppSpace(double radius) : ob::ReedsSheppStateSpace(radius) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    return memo_.get(a, b, [&] { return ob::ReedsSheppStateSpace::distance(a, b); });
  }
  /// The shortest curve's length with its reverse parts counted `penalty` times [m].
  double weighted_length(const ob::State* a, const ob::State* b, double penalty) const {
    const ReedsSheppPath path = reedsShepp(a, b);
    double forward = 0.0, reverse = 0.0;
    for (double len : path.length_) (len < 0.0 ? reverse : forward) += std::abs(len);
    return rho_ * (forward + penalty * reverse);
  }
  double sample(const Pose2& a, const Pose2& b, double step,
                std::vector<CurvePoint>& out) const override {
    out.clear();
    // Three small allocations per call: keeping them as members measured no gain (100 mountain
    // pairs).
    ob::State* from = allocState();
    ob::State* to = allocState();
    ob::State* tmp = allocState();
    set_pose(from, a);
    set_pose(to, b);
    const ReedsSheppPath path = reedsShepp(from, to);
    const double total = path.length();  // in turning radii
    double done = 0.0;
    for (int k = 0; k < 5 && total > 0.0; ++k) {
      const double seg = std::abs(path.length_[k]);
      if (seg <= 0.0) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(seg * rho_ / step)));
      for (int i = 1; i <= n; ++i) {
        const double s = done + seg * i / n;
        interpolate(from, path, std::min(1.0, s / total), tmp);
        out.push_back({pose_of(tmp), s * rho_});
      }
      // A cusp where the next non-empty segment drives the other way.
      for (int j = k + 1; j < 5; ++j)
        if (path.length_[j] != 0.0) {
          out.back().cusp = (path.length_[j] > 0.0) != (path.length_[k] > 0.0);
          break;
        }
      done += seg;
    }
    if (out.empty()) out.push_back({b, 0.0});
    out.back().pose = b;  // exactly
    freeState(from);
    freeState(to);
    freeState(tmp);
    return total * rho_;
  }

 private:
  DistanceMemo memo_;
};

/// Path length with reverse driving counted frontend.reverse_penalty times (>= 1), so that RRT*
/// prefers driving forward. The curve is still the shortest one (OMPL's Reeds-Shepp words are
/// ranked by length), and the nearest-neighbour distance stays its length: a lower bound of this
/// cost, so OMPL's cost heuristics and informed sampling stay admissible.
class ReverseWeightedLength : public ob::PathLengthOptimizationObjective {
 public:
  ReverseWeightedLength(const ob::SpaceInformationPtr& si, const ReedsSheppSpace& space,
                        double penalty)
      : ob::PathLengthOptimizationObjective(si), space_(space), penalty_(penalty) {
    description_ = "Path length, reverse driving weighted by " + std::to_string(penalty);
  }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(memo_.get(a, b, [&] { return space_.weighted_length(a, b, penalty_); }));
  }

 private:
  const ReedsSheppSpace& space_;
  double penalty_;
  DistanceMemo memo_;
};

/// Checks a motion along its curve: samples at most `step` apart (cusps included), and every cell
/// the curve can touch between consecutive samples (PoseChecker::segment_valid), end state
/// included.
class CurveValidator : public ob::MotionValidator {
 public:
  CurveValidator(const ob::SpaceInformationPtr& si, const CurveSampler& curves,
                 const PoseChecker& checker, double radius, double step)
      : ob::MotionValidator(si),
        curves_(curves),
        checker_(checker),
        step_(step),
        pad_(segment_pad(step, 1.0 / radius)) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return check(s1, s2, unused);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    return check(s1, s2, last_valid);
  }

 private:
  bool check(const ob::State* s1, const ob::State* s2,
             std::pair<ob::State*, double>& last_valid) const {
    const double len = curves_.sample(pose_of(s1), pose_of(s2), step_, points_);
    Pose2 prev = pose_of(s1);
    double prev_s = 0.0;
    bool ok = true;
    for (const CurvePoint& p : points_) {
      // A cusp is a stop: the robot must be able to stand there (checked at every pose anyway
      // under frontend.require_standstill).
      if (!checker_.segment_valid(prev, p.pose, pad_.xy, pad_.yaw) ||
          (p.cusp && !checker_.standstill() && !checker_.can_stop(p.pose))) {
        ok = false;
        break;
      }
      prev = p.pose;
      prev_s = p.s;
    }
    if (!ok && last_valid.first) {
      set_pose(last_valid.first, prev);
      last_valid.second = len > 0.0 ? prev_s / len : 0.0;
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  const CurveSampler& curves_;
  const PoseChecker& checker_;
  double step_;
  SegmentPad pad_;
  mutable std::vector<CurvePoint> points_;  // one planner, one thread: a reused buffer
};

/// Exact nearest neighbours under the curve distance (Dubins or Reeds-Shepp): elements are
/// bucketed by (x, y), and since such a curve is never shorter than the straight line, rings of
/// buckets are searched outward until the next ring is farther (in the plane) than the k-th best
/// curve distance.
/// Each distance is computed once per query (OMPL's linear structure re-computes them inside a
/// sort), and ties keep insertion order, so results are deterministic.
template <typename T>
class XyGridNN : public ompl::NearestNeighbors<T> {
 public:
  using XyFn = std::function<std::pair<double, double>(const T&)>;
  XyGridNN(XyFn xy, double cell) : xy_(std::move(xy)), cell_(cell) {}
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    cells_.clear();
    all_.clear();
    seq_ = 0;
    have_ = false;
  }
  void add(const T& d) override {
    const auto [cx, cy] = cell_of(d);
    cells_[key(cx, cy)].push_back({d, seq_++});
    all_.push_back(d);
    if (!have_) {
      lo_x_ = hi_x_ = cx;
      lo_y_ = hi_y_ = cy;
      have_ = true;
    }
    lo_x_ = std::min(lo_x_, cx);
    hi_x_ = std::max(hi_x_, cx);
    lo_y_ = std::min(lo_y_, cy);
    hi_y_ = std::max(hi_y_, cy);
  }
  bool remove(const T& d) override {
    const auto [cx, cy] = cell_of(d);
    auto it = cells_.find(key(cx, cy));
    if (it == cells_.end()) return false;
    auto& v = it->second;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].value == d) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        all_.erase(std::find(all_.begin(), all_.end(), d));
        return true;
      }
    return false;
  }
  T nearest(const T& q) const override {
    std::vector<T> v;
    nearestK(q, 1, v);
    if (v.empty()) throw ompl::Exception("XyGridNN: no elements");
    return v.front();
  }
  void nearestK(const T& q, std::size_t k, std::vector<T>& nbh) const override {
    search(q, k, std::numeric_limits<double>::infinity(), nbh);
  }
  void nearestR(const T& q, double radius, std::vector<T>& nbh) const override {
    search(q, std::numeric_limits<std::size_t>::max(), radius, nbh);
  }
  std::size_t size() const override { return all_.size(); }
  void list(std::vector<T>& data) const override { data = all_; }

 private:
  struct Item {
    T value;
    std::size_t seq;
  };
  struct Hit {
    double d;
    std::size_t seq;
    T value;
    bool operator<(const Hit& o) const { return d < o.d || (d == o.d && seq < o.seq); }
  };
  std::pair<int, int> cell_of(const T& d) const {
    const auto [x, y] = xy_(d);
    return {static_cast<int>(std::floor(x / cell_)), static_cast<int>(std::floor(y / cell_))};
  }
  static std::int64_t key(int cx, int cy) {
    return static_cast<std::int64_t>(
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
        static_cast<std::uint32_t>(cy));
  }
  void search(const T& q, std::size_t k, double radius, std::vector<T>& out) const {
    out.clear();
    if (all_.empty() || k == 0) return;
    const auto [qx, qy] = cell_of(q);
    const int max_ring = std::max({qx - lo_x_, hi_x_ - qx, qy - lo_y_, hi_y_ - qy, 0});
    std::priority_queue<Hit> best;  // max-heap of the k best so far
    const auto [px, py] = xy_(q);
    auto consider = [&](int cx, int cy) {
      const auto it = cells_.find(key(cx, cy));
      if (it == cells_.end()) return;
      for (const Item& item : it->second) {
        // The straight line is a lower bound: skip the curve (tens of trigonometric calls for
        // Reeds-Shepp) when even it cannot enter the result (equal may still win a tie on seq).
        const auto [ix, iy] = xy_(item.value);
        const double lower = std::hypot(ix - px, iy - py);
        if (lower > radius || (best.size() == k && lower > best.top().d)) continue;
        const double d = this->distFun_(item.value, q);
        if (d > radius) continue;
        const Hit h{d, item.seq, item.value};
        if (best.size() < k) {
          best.push(h);
        } else if (h < best.top()) {
          best.pop();
          best.push(h);
        }
      }
    };
    for (int r = 0; r <= max_ring; ++r) {
      // Every point of ring r is at least (r - 1) cells away in the plane.
      const double lower = std::max(0, r - 1) * cell_;
      if (lower > radius) break;
      if (best.size() == k && lower > best.top().d) break;
      if (r == 0) {
        consider(qx, qy);
        continue;
      }
      for (int dx = -r; dx <= r; ++dx) {
        consider(qx + dx, qy - r);
        consider(qx + dx, qy + r);
      }
      for (int dy = -r + 1; dy <= r - 1; ++dy) {
        consider(qx - r, qy + dy);
        consider(qx + r, qy + dy);
      }
    }
    std::vector<Hit> hits;
    hits.reserve(best.size());
    while (!best.empty()) {
      hits.push_back(best.top());
      best.pop();
    }
    for (auto it = hits.rbegin(); it != hits.rend(); ++it) out.push_back(it->value);
  }

  XyFn xy_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<Item>> cells_;
  std::vector<T> all_;
  std::size_t seq_ = 0;
  bool have_ = false;
  int lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

constexpr double kNnCellM = 0.5;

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
    this->nn_ = nn;
  }
};

std::uint32_t stream_seed(std::uint64_t seed, std::uint64_t salt) {
  // splitmix64 finaliser: nearby seeds give unrelated streams.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z & 0xffffffffu) | 1u;
}

double ms_since(std::chrono::steady_clock::time_point t0) { return elapsed_ms(t0); }

}  // namespace

OmplFrontEnd::OmplFrontEnd(const config::Config& config, const mapping::TerrainMap& map)
    : config_(config),
      map_(map),
      checker_(map, config.frontend.occupancy, config.frontend.require_standstill),
      radius_m_(turning_radius(config.vehicle) * config.frontend.turning_radius_factor),
      step_m_(config.frontend.check_step_cells * map.spec().xy_resolution) {
  install_log_bridge();
}

const char* OmplFrontEnd::name() const {
  switch (config_.frontend.planner) {
    case config::FrontEndKind::kInformedRrtStar:
      return "informed_rrtstar";
    case config::FrontEndKind::kBitStar:
      return "bitstar";
    default:
      return "rrtstar";
  }
}

FrontEndResult OmplFrontEnd::plan(const Pose2& start, const Pose2& goal, std::uint64_t seed) const {
  const auto t0 = std::chrono::steady_clock::now();
  FrontEndResult result = check_endpoints(checker_, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  const auto& fc = config_.frontend;
  const mapping::GridSpec& g = map_.spec();

  std::shared_ptr<ob::SE2StateSpace> space;
  const CurveSampler* curves = nullptr;
  const ReedsSheppSpace* reeds_shepp = nullptr;
  if (fc.state_space == config::StateSpaceKind::kReedsShepp) {
    auto rs = std::make_shared<ReedsSheppSpace>(radius_m_);
    curves = rs.get();
    reeds_shepp = rs.get();
    space = rs;
  } else {
    auto dubins = std::make_shared<DubinsSpace>(radius_m_);
    curves = dubins.get();
    space = dubins;
  }
  // Samples around the pair, not over a field map of hundreds of metres (on the 10 m scenes the
  // box holds the whole map). The budget grows with the distance in the same spirit.
  const double distance = std::hypot(goal.x - start.x, goal.y - start.y);
  const double margin = fc.sampling_margin_m + 0.25 * distance;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::max(g.x_min, std::min(start.x, goal.x) - margin));
  bounds.setHigh(0, std::min(g.x_max(), std::max(start.x, goal.x) + margin));
  bounds.setLow(1, std::max(g.y_min, std::min(start.y, goal.y) - margin));
  bounds.setHigh(1, std::min(g.y_max(), std::max(start.y, goal.y) + margin));
  space->setBounds(bounds);
  const long long max_iterations =
      std::max<long long>(fc.max_iterations, std::llround(fc.iterations_per_m * distance));
  const std::uint32_t sampler_seed = stream_seed(seed, 1);
  EndpointLines lines{start, goal, fc.endpoint_bias, 3.0 * radius_m_, reeds_shepp != nullptr};
  space->setStateSamplerAllocator([sampler_seed, lines](const ob::StateSpace* s) {
    return std::make_shared<SeededSe2Sampler>(s, sampler_seed, lines);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const PoseChecker& checker = checker_;
  si->setStateValidityChecker([&checker](const ob::State* st) {
    const auto* s = st->as<ob::SE2StateSpace::StateType>();
    return checker.valid(s->getX(), s->getY(), s->getYaw());
  });
  // Motions are checked every step_m_ along the curve (a fraction of a grid cell).
  si->setMotionValidator(
      std::make_shared<CurveValidator>(si, *curves, checker_, radius_m_, step_m_));
  si->setStateValidityCheckingResolution(step_m_ / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<ob::SE2StateSpace> s(space), gl(space);
  s->setXY(start.x, start.y);
  s->setYaw(wrap_angle(start.yaw));
  gl->setXY(goal.x, goal.y);
  gl->setYaw(wrap_angle(goal.yaw));
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  // A tiny threshold: a solution ends exactly at the goal state (sampled by goal biasing).
  pdef->setStartAndGoalStates(s, gl, 1e-9);
  ob::OptimizationObjectivePtr objective;
  const bool weighted = reeds_shepp && fc.reverse_penalty != 1.0;
  if (weighted)
    objective = std::make_shared<ReverseWeightedLength>(si, *reeds_shepp, fc.reverse_penalty);
  else
    objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  pdef->setOptimizationObjective(objective);

  // The shortest curve from start to goal is the optimal path whenever it is valid (with the
  // plain length objective): then no tree is grown (frontend.direct_curve).
  std::vector<const ob::State*> states;
  const bool direct = fc.direct_curve && !weighted && si->checkMotion(s.get(), gl.get());
  if (direct) {
    states = {s.get(), gl.get()};
    result.iterations = 0;
    result.first_solution_ms = ms_since(t0);
  } else {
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
    long long iterations = 0, first_iteration = -1;
    double first_ms = 0.0;
    bool timed_out = false;
    // CPU time: machine load cannot change a status. Like the iteration budget, the safety net
    // grows with the pair (per 20 m of start-goal distance, never less than time_limit_s).
    const double time_limit_s = fc.time_limit_s * std::max(1.0, distance / 20.0);
    const CpuBudget budget(time_limit_s);
    ob::PlannerTerminationCondition ptc([&] {
      ++iterations;
      if (first_iteration < 0 && has_solution()) {
        first_iteration = iterations;
        first_ms = ms_since(t0);
      }
      if (first_iteration >= 0 && iterations - first_iteration >= fc.refine_iterations) return true;
      if (iterations >= max_iterations) return true;
      if ((iterations & 63) == 0 && budget.exhausted()) {
        timed_out = true;
        return true;
      }
      return false;
    });
    const ob::PlannerStatus ps = planner->solve(ptc);
    result.iterations = iterations;
    result.first_solution_ms = first_ms;
    if (ps != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      result.status = timed_out ? PlanStatus::kTimeout : PlanStatus::kNoPath;
      result.message = std::string(name()) + ": no path after " + std::to_string(iterations) +
                       " iterations" +
                       (timed_out ? " (CPU time limit " + format_double(time_limit_s) + " s)" : "");
      result.time_ms = ms_since(t0);
      return result;
    }
    auto* solution = pdef->getSolutionPath()->as<og::PathGeometric>();
    states.assign(solution->getStates().begin(), solution->getStates().end());
  }
  if (fc.simplify && !direct) {
    // Greedy shortcutting: from each kept state, jump to the farthest state the curve reaches
    // validly. Deterministic, and never longer (Dubins and Reeds-Shepp curves are the shortest);
    // with a reverse penalty a shortcut must also not cost more than the states it skips.
    // Cost along the solution up to each state, so a shortcut compares with one subtraction.
    std::vector<double> along(states.size(), 0.0);
    if (weighted)
      for (std::size_t k = 1; k < states.size(); ++k)
        along[k] = along[k - 1] + objective->motionCost(states[k - 1], states[k]).value();
    auto not_costlier = [&](std::size_t a, std::size_t b) {
      if (!weighted) return true;  // plain length: the curve is never longer
      return objective->motionCost(states[a], states[b]).value() <= along[b] - along[a] + 1e-9;
    };
    std::vector<const ob::State*> kept{states.front()};
    std::size_t i = 0;
    while (i + 1 < states.size()) {
      std::size_t j = states.size() - 1;
      while (j > i + 1 && !(not_costlier(i, j) && si->checkMotion(states[i], states[j]))) --j;
      kept.push_back(states[j]);
      i = j;
    }
    states = kept;
  }
  // Densify along the curves (cusps included), ending exactly at the goal.
  Path path{pose_of(states.front())};
  std::vector<CurvePoint> points;
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    length += curves->sample(pose_of(states[k]), pose_of(states[k + 1]), step_m_, points);
    for (const CurvePoint& p : points) path.push_back(p.pose);
  }
  path.front() = {start.x, start.y, wrap_angle(start.yaw)};
  path.back() = {goal.x, goal.y, wrap_angle(goal.yaw)};
  result.status = PlanStatus::kOk;
  result.path = std::move(path);
  result.length_m = length;
  result.time_ms = ms_since(t0);
  return result;
}

}  // namespace uneven::frontend
