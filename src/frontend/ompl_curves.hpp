#pragma once
// Private to the front-end module: OMPL state spaces of bounded-curvature curves (Dubins,
// Reeds-Shepp), the reverse-weighted length objective and the motion validator along the
// curves.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <vector>

#include "uneven/frontend/dubins.hpp"
#include "uneven/frontend/front_end.hpp"

namespace uneven::frontend::ompl_detail {

namespace ob = ompl::base;

inline Pose2 pose_of(const ob::State* st) {
  const auto* s = st->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

inline void set_pose(ob::State* st, const Pose2& p) {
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
  /// Called with each pose in turn; returning false stops the walk.
  using Visit = std::function<bool(const CurvePoint&)>;
  virtual ~CurveSampler() = default;
  /// Poses along the curve from a to b at most `step` apart along it: after a, ending exactly at b,
  /// with every cusp (a change of driving direction) as a sample of its own, so that straight
  /// interpolation between neighbours never crosses one. Handed to `visit` one by one, so that a
  /// motion check computes no pose beyond its first invalid one (`a` and `b` must not be what
  /// `visit` changes). Returns the curve's length [m].
  virtual double walk(const Pose2& a, const Pose2& b, double step, const Visit& visit) const = 0;
  /// All of walk's poses.
  double sample(const Pose2& a, const Pose2& b, double step, std::vector<CurvePoint>& out) const {
    out.clear();
    return walk(a, b, step, [&out](const CurvePoint& p) {
      out.push_back(p);
      return true;
    });
  }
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
  double walk(const Pose2& a, const Pose2& b, double step, const Visit& visit) const override {
    const DubinsPath path(a, b, radius_);
    const double len = path.length();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i < n; ++i)
      if (!visit({path.at(len * i / n), len * i / n})) return len;
    visit({b, len});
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
  double walk(const Pose2& a, const Pose2& b, double step, const Visit& visit) const override {
    // Three small allocations per call: keeping them as members measured no gain (100 mountain
    // pairs).
    ob::State* from = allocState();
    ob::State* to = allocState();
    ob::State* tmp = allocState();
    set_pose(from, a);
    set_pose(to, b);
    const ReedsSheppPath path = reedsShepp(from, to);
    const double total = path.length();  // in turning radii
    AlongPath along(path, a.yaw);
    int last = -1;  // the last segment of non-zero length
    for (int k = 0; k < 5; ++k)
      if (path.length_[k] != 0.0) last = k;
    double done = 0.0;
    bool more = true, visited = false;
    for (int k = 0; k < 5 && total > 0.0 && more; ++k) {
      const double seg = std::abs(path.length_[k]);
      if (seg <= 0.0) continue;
      // A cusp where the next non-empty segment drives the other way.
      bool cusp = false;
      for (int j = k + 1; j < 5; ++j)
        if (path.length_[j] != 0.0) {
          cusp = (path.length_[j] > 0.0) != (path.length_[k] > 0.0);
          break;
        }
      const int n = std::max(1, static_cast<int>(std::ceil(seg * rho_ / step)));
      for (int i = 1; i <= n && more; ++i) {
        const double s = done + seg * i / n;
        CurvePoint p{b, s * rho_, i == n && cusp};  // the curve's last pose: b exactly
        if (k != last || i != n) {
          const AlongPath::Unit u = along.at(std::min(1.0, s / total) * total);
          set_pose(tmp, {u.x * rho_ + a.x, u.y * rho_ + a.y, u.phi});
          getSubspace(1)->enforceBounds(tmp->as<StateType>()->as<ob::SO2StateSpace::StateType>(1));
          p.pose = pose_of(tmp);
        }
        more = visit(p);
        visited = true;
      }
      done += seg;
    }
    if (!visited) visit({b, 0.0});
    freeState(from);
    freeState(to);
    freeState(tmp);
    return total * rho_;
  }

 private:
  /// OMPL's interpolate(from, path, t, state) step for step (the same arithmetic, so the same
  /// poses), in units of the turning radius relative to the start, without its allocation per
  /// pose and with the pose after each whole segment computed once: a motion check asks for
  /// hundreds of poses along one path, and OMPL starts each from the first segment.
  class AlongPath {
   public:
    struct Unit {
      double x, y, phi;
    };
    AlongPath(const ReedsSheppPath& path, double yaw) : path_(path) {
      prefix_[0] = {0.0, 0.0, yaw};
    }
    /// The pose `seg` turning radii along the path.
    Unit at(double seg) {
      Unit u = prefix_[0];
      bool whole = true;  // every segment so far driven to its end
      for (int i = 0; i < 5 && seg > 0; ++i) {
        const double len = path_.length_[i];
        double v;
        if (len < 0) {
          v = std::max(-seg, len);
          seg += v;
        } else {
          v = std::min(seg, len);
          seg -= v;
        }
        whole = whole && v == len;
        if (whole && i + 1 < known_) {
          u = prefix_[i + 1];
          continue;
        }
        u = advance(u, path_.type_[i], v);
        if (whole && i + 1 == known_) prefix_[known_++] = u;
      }
      return u;
    }

   private:
    static Unit advance(const Unit& u, ReedsSheppPathSegmentType type, double v) {
      const double phi = u.phi;
      switch (type) {
        case RS_LEFT:
          return {u.x + std::sin(phi + v) - std::sin(phi), u.y - std::cos(phi + v) + std::cos(phi),
                  phi + v};
        case RS_RIGHT:
          return {u.x - std::sin(phi - v) + std::sin(phi), u.y + std::cos(phi - v) - std::cos(phi),
                  phi - v};
        case RS_STRAIGHT:
          return {u.x + v * std::cos(phi), u.y + v * std::sin(phi), phi};
        default:
          return u;
      }
    }
    const ReedsSheppPath& path_;
    std::array<Unit, 6> prefix_{};  // prefix_[i]: after segments 0 .. i-1, each whole
    int known_ = 1;
  };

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
/// included. No stretch between stops may be shorter than kMinStretchM: the back end cannot
/// shape such a nudge, and joined to its neighbour it leaves a stretch that cannot be driven (a
/// reverse stretch ending 2 cm behind the goal's pose: mountain pair 53 grew it into a 77 s
/// detour). A curve knows its stretches between two cusps, and its first or last stretch where
/// it starts at the query's start or ends at its goal.
class CurveValidator : public ob::MotionValidator {
 public:
  CurveValidator(const ob::SpaceInformationPtr& si, const CurveSampler& curves,
                 const PoseChecker& checker, double radius, double step, const Pose2& start,
                 const Pose2& goal)
      : ob::MotionValidator(si),
        curves_(curves),
        checker_(checker),
        step_(step),
        pad_(segment_pad(step, 1.0 / radius)),
        start_(start),
        goal_(goal) {}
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
    const Pose2 start = pose_of(s1);  // not prev, which the visitor moves along
    const Pose2 end = pose_of(s2);
    Pose2 prev = start;
    double prev_s = 0.0;
    // Arc length and pose of the last cusp so far, or of the query's start (a stop too); -1 for
    // neither.
    double stop_s = same(start, start_) ? 0.0 : -1.0;
    Pose2 stop = start;
    bool ok = true;
    const double len = curves_.walk(start, end, step_, [&](const CurvePoint& p) {
      // A cusp is a stop: the robot must be able to stand there (checked at every pose anyway
      // under frontend.require_standstill).
      ok = checker_.segment_valid(prev, p.pose, pad_.xy, pad_.yaw) &&
           !(p.cusp && !checker_.standstill() && !checker_.can_stop(p.pose)) &&
           !(p.cusp && is_nudge(stop_s, p.s));
      if (ok) {
        prev = p.pose;
        prev_s = p.s;
        if (p.cusp) {
          stop_s = p.s;
          stop = p.pose;
        }
      }
      return ok;
    });
    if (ok && stop_s > 0.0 && same(end, goal_) && is_nudge(stop_s, len)) {
      ok = false;  // valid up to its last cusp
      prev = stop;
      prev_s = stop_s;
    }
    if (!ok && last_valid.first) {
      set_pose(last_valid.first, prev);
      last_valid.second = len > 0.0 ? prev_s / len : 0.0;
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  static bool same(const Pose2& a, const Pose2& b) {
    return a.x == b.x && a.y == b.y && a.yaw == b.yaw;
  }
  /// A stretch from a stop at `from` (negative: none) to `to` too short to drive but not
  /// shorter than one check step: a shorter one is below what the check resolves (RS curves
  /// turn on the spot with millimetre wiggles; refused, they left desert seed 2 pair 63 without
  /// a path), and joined to its neighbour it moves the stretch's end by less than that.
  bool is_nudge(double from, double to) const {
    const double stretch = to - from;
    return from >= 0.0 && stretch >= step_ && stretch < kMinStretchM;
  }
  const CurveSampler& curves_;
  const PoseChecker& checker_;
  double step_;
  SegmentPad pad_;
  Pose2 start_, goal_;  ///< the query's; curves from or to them end stretches there
};

}  // namespace uneven::frontend::ompl_detail
