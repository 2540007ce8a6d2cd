#pragma once
// Private to the front-end module: the OMPL sampler of the RRT-family front ends.
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven::frontend::ompl_detail {

namespace ob = ompl::base;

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
      false;            ///< lines on both sides (Reeds-Shepp), else only where a forward car drives
  double disc_m = 0.0;  ///< radius of the discs around the endpoints also sampled [m]; 0 = none
};

/// Where else the sampler draws: about a guide polyline (an xy shortest path; issue 32), a point
/// of it at random, moved across by a normal of `width_m`, headed along the polyline there
/// (forward: with the opposite heading half the time, Reeds-Shepp trees grew 40-60 m reverses).
struct Corridor {
  /// Shared with the query, which may fill it while the tree grows; null or < 2 points: none.
  std::shared_ptr<const std::vector<std::array<double, 2>>> points;
  double probability = 0.0;
  double width_m = 1.0;
};

class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, std::uint32_t seed, const EndpointLines& lines = {},
                   Corridor corridor = {})
      : ob::StateSampler(space), lines_(lines), corridor_(std::move(corridor)) {
    rng_.setLocalSeed(seed);
    const auto* se2 = space->as<ob::SE2StateSpace>();
    bounds_ = se2->getBounds();
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    if (corridor_.points && corridor_.points->size() >= 2 && corridor_.probability > 0.0 &&
        rng_.uniform01() < corridor_.probability) {
      const auto& pts = *corridor_.points;
      const auto k = static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(pts.size()) - 2));
      const double f = rng_.uniform01();
      const double dx = pts[k + 1][0] - pts[k][0], dy = pts[k + 1][1] - pts[k][1];
      s->setXY(clampx(pts[k][0] + f * dx + rng_.gaussian(0.0, corridor_.width_m), 0),
               clampx(pts[k][1] + f * dy + rng_.gaussian(0.0, corridor_.width_m), 1));
      s->setYaw(wrap_angle(std::atan2(dy, dx) + rng_.gaussian(0.0, 0.3)));
      return;
    }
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
    if (lines_.disc_m > 0.0 && rng_.uniform01() < lines_.probability) {
      // Around an endpoint, any heading: the manoeuvres that reach a tight pose.
      const Pose2& e = rng_.uniform01() < 0.5 ? lines_.goal : lines_.start;
      const double r = lines_.disc_m * std::sqrt(rng_.uniform01());
      const double a = rng_.uniformReal(-kPi, kPi);
      s->setXY(clampx(e.x + r * std::cos(a), 0), clampx(e.y + r * std::sin(a), 1));
      s->setYaw(rng_.uniformReal(-kPi, kPi));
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
  Corridor corridor_;
  double clampx(double v, int axis) const {
    return std::min(std::max(v, bounds_.low[axis]), bounds_.high[axis]);
  }
  ob::RealVectorBounds bounds_{2};
};

}  // namespace uneven::frontend::ompl_detail
