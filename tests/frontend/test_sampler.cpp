// The RRT-family sampler (ompl_sampler.hpp): how often it draws on the endpoints' heading lines
// and in the discs around them.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>
#include <memory>

#include "ompl_sampler.hpp"

namespace uneven::frontend::ompl_detail {
namespace {

/// Shares of `n` samples within `radius` of an endpoint, and the mean |yaw| of those not on
/// an endpoint itself (a heading line of length 0 puts its samples there).
struct Shares {
  double near_endpoint = 0.0, mean_abs_yaw_off_endpoint = 0.0;
};
Shares draw(const EndpointLines& lines, double radius, int n) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(100.0);
  space->setBounds(bounds);
  SeededSe2Sampler sampler(space.get(), 11, lines);
  ob::ScopedState<ob::SE2StateSpace> st(space);
  int near = 0, off = 0;
  double yaw_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    sampler.sampleUniform(st.get());
    for (const Pose2& e : {lines.start, lines.goal}) {
      const double d = std::hypot(st->getX() - e.x, st->getY() - e.y);
      if (d > radius) continue;
      ++near;
      if (d > 1e-9) {
        ++off;
        yaw_sum += std::abs(st->getYaw());
      }
    }
  }
  return {static_cast<double>(near) / n, off > 0 ? yaw_sum / off : 0.0};
}

TEST(FrontEndSampling, DiscsAroundTheEndpointsAreSampledAtTheEndpointBias) {
  EndpointLines lines{{20.0, 30.0, 0.3}, {70.0, 60.0, -2.0}, 0.1, 0.0, true};
  const double disc_share = 2 * M_PI * 3.0 * 3.0 / (100.0 * 100.0);  // both discs in the box
  // Without discs: the line samples (on the endpoints here) and the uniform ones that fall near.
  const Shares plain = draw(lines, 3.0, 200000);
  EXPECT_NEAR(plain.near_endpoint, 0.1 + 0.9 * disc_share, 0.004);
  // With 3 m discs: a tenth of the remaining samples too, at any heading.
  lines.disc_m = 3.0;
  const Shares discs = draw(lines, 3.0, 200000);
  EXPECT_NEAR(discs.near_endpoint, 0.1 + 0.9 * 0.1 + 0.81 * disc_share, 0.004);
  EXPECT_NEAR(discs.mean_abs_yaw_off_endpoint, M_PI / 2, 0.05);
  // None falls outside its disc: the share within 3 m equals the share within 3.5 m but for
  // the uniform samples of the ring between.
  const Shares wider = draw(lines, 3.5, 200000);
  EXPECT_NEAR(wider.near_endpoint - discs.near_endpoint, 0.81 * 2 * M_PI * (3.5 * 3.5 - 9.0) / 1e4,
              0.002);
}

}  // namespace
}  // namespace uneven::frontend::ompl_detail
