#include "uneven/frontend/initial_guess.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace uneven::frontend {

namespace {

constexpr int kMinPieces = 3;

/// Ramp time of the speed profile at an end where the robot is at rest (a cusp) [s].
constexpr double kRampTimeS = 1.0;

/// Fraction of the arc length travelled at each fraction of the time, for a speed that ramps
/// smoothly up from rest and down to rest where the segment stops (uniform elsewhere): the
/// waypoints of uniform time pieces then sit where a robot that stops would be.
struct ArcProfile {
  std::vector<double> s;  // at u = k / (s.size() - 1); empty: uniform, s(u) = u
  double at(double u) const {
    if (s.empty()) return u;
    const double q = std::clamp(u, 0.0, 1.0) * static_cast<double>(s.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(q), s.size() - 2);
    return s[k] + (q - static_cast<double>(k)) * (s[k + 1] - s[k]);
  }
};

ArcProfile arc_profile(bool ramp_start, bool ramp_end, double ramp_fraction) {
  constexpr int kSteps = 512;
  if (!ramp_start && !ramp_end) return {};
  const double rho = std::clamp(ramp_fraction, 1e-3, 0.4);
  auto smooth = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
  };
  auto speed = [&](double u) {
    return (ramp_start ? smooth(u / rho) : 1.0) * (ramp_end ? smooth((1.0 - u) / rho) : 1.0);
  };
  ArcProfile p;
  p.s.assign(kSteps + 1, 0.0);
  for (int k = 1; k <= kSteps; ++k)
    p.s[k] =
        p.s[k - 1] + 0.5 * (speed((k - 1.0) / kSteps) + speed(static_cast<double>(k) / kSteps));
  for (double& v : p.s) v /= p.s.back();
  return p;
}

/// The guess for one direction segment; `stop_start` / `stop_goal`: zero velocity there (a cusp).
InitialGuess guess_for(const Path& path, const config::BackendConfig& be, int direction,
                       bool stop_start, bool stop_goal) {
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
  // At least three pieces: one quintic between fixed ends has no freedom left to follow the
  // path's heading (short Reeds-Shepp manoeuvres stayed not converged on side slip with one).
  const int m = std::max(kMinPieces, static_cast<int>(std::lround(length / be.piece_length_m)));
  const int omega = be.yaw_pieces_per_piece * m;
  g.total_time_s = be.time_factor * length / be.mean_speed_mps;
  // Where the segment stops (a cusp), the waypoints follow a speed that ramps to rest; at the
  // start and goal (boundary speed, uniform spacing) a ramp measured worse (README).
  const ArcProfile arc = arc_profile(stop_start, stop_goal, kRampTimeS / g.total_time_s);
  for (int i = 0; i <= m; ++i) {
    double x, y, th;
    at(length * arc.at(static_cast<double>(i) / m), x, y, th);
    g.xy.emplace_back(x, y);
  }
  for (int i = 0; i <= omega; ++i) {
    double x, y, th;
    at(length * arc.at(static_cast<double>(i) / omega), x, y, th);
    g.yaw.push_back(th);
  }
  // Ends exactly at the path's end poses.
  g.xy.front() = {path.front().x, path.front().y};
  g.xy.back() = {path.back().x, path.back().y};
  g.yaw.front() = yaw.front();
  g.yaw.back() = yaw.back();
  g.direction = direction;
  const double v0 = stop_start ? 0.0 : direction * be.boundary_speed_mps;
  const double v1 = stop_goal ? 0.0 : direction * be.boundary_speed_mps;
  g.start_velocity = v0 * Eigen::Vector2d(std::cos(yaw.front()), std::sin(yaw.front()));
  g.goal_velocity = v1 * Eigen::Vector2d(std::cos(yaw.back()), std::sin(yaw.back()));
  return g;
}

}  // namespace

InitialGuess make_initial_guess(const Path& path, const config::BackendConfig& be) {
  return guess_for(path, be, 1, false, false);
}

std::vector<InitialGuess> make_initial_guesses(const Path& path, const config::BackendConfig& be,
                                               const config::LimitsConfig& limits) {
  const std::vector<PathSegment> segments = split_at_cusps(path);
  std::vector<InitialGuess> out;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const bool stop_start = i > 0, stop_goal = i + 1 < segments.size();
    InitialGuess g = guess_for(segments[i].poses, be, segments[i].direction, stop_start, stop_goal);
    // Minimum-jerk rest to rest over L in T peaks at 5.77 L / T^2.
    if (stop_start || stop_goal)
      g.total_time_s =
          std::max(g.total_time_s, std::sqrt(5.77 * g.length_m / (0.5 * limits.a_lon_mps2)));
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace uneven::frontend
