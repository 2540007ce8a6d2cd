#include "uneven/frontend/initial_guess.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace uneven::frontend {

InitialGuess make_initial_guess(const Path& path, const config::BackendConfig& be) {
  assert(path.size() >= 2);
  // Cumulative arc length and unwrapped yaw (continuous, so the yaw polynomials never jump 2 pi).
  std::vector<double> s(path.size(), 0.0), yaw(path.size(), path.front().yaw);
  for (std::size_t i = 1; i < path.size(); ++i) {
    s[i] = s[i - 1] + std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    yaw[i] = yaw[i - 1] + wrap_angle(path[i].yaw - path[i - 1].yaw);
  }
  const double length = s.back();
  assert(length > 0.0);
  auto at = [&](double target, double& x, double& y, double& th) {
    const auto it = std::lower_bound(s.begin(), s.end(), target);
    std::size_t j = static_cast<std::size_t>(std::distance(s.begin(), it));
    if (j == 0) j = 1;
    if (j >= s.size()) j = s.size() - 1;
    const double seg = s[j] - s[j - 1];
    const double t = seg > 0.0 ? std::clamp((target - s[j - 1]) / seg, 0.0, 1.0) : 1.0;
    x = path[j - 1].x + t * (path[j].x - path[j - 1].x);
    y = path[j - 1].y + t * (path[j].y - path[j - 1].y);
    th = yaw[j - 1] + t * (yaw[j] - yaw[j - 1]);
  };
  InitialGuess g;
  g.length_m = length;
  const int m = std::max(1, static_cast<int>(std::lround(length / be.piece_length_m)));
  const int omega = be.yaw_pieces_per_piece * m;
  for (int i = 0; i <= m; ++i) {
    double x, y, th;
    at(length * i / m, x, y, th);
    g.xy.emplace_back(x, y);
  }
  for (int i = 0; i <= omega; ++i) {
    double x, y, th;
    at(length * i / omega, x, y, th);
    g.yaw.push_back(th);
  }
  // Ends exactly at the path's end poses.
  g.xy.front() = {path.front().x, path.front().y};
  g.xy.back() = {path.back().x, path.back().y};
  g.yaw.front() = yaw.front();
  g.yaw.back() = yaw.back();
  g.total_time_s = be.time_factor * length / be.mean_speed_mps;
  g.start_velocity = be.boundary_speed_mps * Eigen::Vector2d(std::cos(yaw.front()), std::sin(yaw.front()));
  g.goal_velocity = be.boundary_speed_mps * Eigen::Vector2d(std::cos(yaw.back()), std::sin(yaw.back()));
  return g;
}

}  // namespace uneven::frontend
