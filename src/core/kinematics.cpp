#include "uneven/core/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/core/types.hpp"

namespace uneven {

std::vector<KinematicSample> sample_kinematics(const Trajectory& tr, double dt) {
  const double total = tr.duration();
  const int n = std::max(1, static_cast<int>(std::ceil(total / dt - 1e-9)));
  std::vector<KinematicSample> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  QuinticCursor xy(tr.xy), yaw(tr.yaw);
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(total, i * dt);
    xy.seek(t);
    yaw.seek(t);
    out.push_back({t, xy.value(0, 0), xy.value(0, 1), yaw.value(0, 0), xy.value(1, 0),
                   xy.value(1, 1), xy.value(2, 0), xy.value(2, 1), yaw.value(1, 0)});
  }
  return out;
}

std::vector<KinematicSample> kinematics_from_poses(const std::vector<TimedPose>& poses) {
  const std::size_t n = poses.size();
  std::vector<KinematicSample> out(n);
  if (n < 2) return out;
  std::vector<double> yaw(n);
  yaw[0] = poses[0].yaw;
  for (std::size_t i = 1; i < n; ++i)
    yaw[i] = yaw[i - 1] + wrap_angle(poses[i].yaw - poses[i - 1].yaw);
  // First derivative of f at i from its neighbours (non-uniform steps allowed).
  auto d1 = [&](auto f, std::size_t i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    return (f(b) - f(a)) / (poses[b].t - poses[a].t);
  };
  std::vector<double> vx(n), vy(n);
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] = d1([&](std::size_t k) { return poses[k].x; }, i);
    vy[i] = d1([&](std::size_t k) { return poses[k].y; }, i);
    out[i] = {poses[i].t, poses[i].x, poses[i].y,
              yaw[i],     vx[i],      vy[i],
              0.0,        0.0,        d1([&](std::size_t k) { return yaw[k]; }, i)};
  }
  for (std::size_t i = 0; i < n; ++i) {
    out[i].ax = d1([&](std::size_t k) { return vx[k]; }, i);
    out[i].ay = d1([&](std::size_t k) { return vy[k]; }, i);
  }
  return out;
}

}  // namespace uneven
