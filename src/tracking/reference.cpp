#include "uneven/tracking/reference.hpp"

#include <algorithm>
#include <cmath>

#include "uneven/core/csv.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

namespace uneven::tracking {

Reference::Reference(const std::vector<KinematicSample>& samples, double wheelbase_m,
                     double max_steer_rad) {
  if (samples.size() < 2) throw InputError("tracking reference: at least two samples are needed");
  const double t0 = samples.front().t;
  for (const KinematicSample& k : samples) {
    const double v = k.vx * std::cos(k.yaw) + k.vy * std::sin(k.yaw);
    const double kappa = k.yaw_rate * v / std::max(v * v, 0.0025);
    t_.push_back(k.t - t0);
    x_.push_back(k.x);
    y_.push_back(k.y);
    yaw_.push_back(k.yaw);
    v_.push_back(v);
    steer_.push_back(std::clamp(std::atan(wheelbase_m * kappa), -max_steer_rad, max_steer_rad));
  }
}

std::array<double, 4> Reference::bounds() const {
  const auto [x0, x1] = std::minmax_element(x_.begin(), x_.end());
  const auto [y0, y1] = std::minmax_element(y_.begin(), y_.end());
  return {*x0, *x1, *y0, *y1};
}

ReferenceState Reference::at(double t) const {
  const std::size_t n = t_.size();
  if (t <= 0.0) return {x_[0], y_[0], yaw_[0], v_[0], steer_[0]};
  if (t >= t_.back()) return {x_[n - 1], y_[n - 1], yaw_[n - 1], 0.0, 0.0};
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
  auto lerp = [s, i](const std::vector<double>& f) { return f[i] + s * (f[i + 1] - f[i]); };
  return {lerp(x_), lerp(y_), lerp(yaw_), lerp(v_), lerp(steer_)};
}

double Reference::distance_to_path(double x, double y, double t, double window_s) const {
  const auto lo = std::lower_bound(t_.begin(), t_.end(), t - window_s) - t_.begin();
  const auto hi = std::upper_bound(t_.begin(), t_.end(), t + window_s) - t_.begin();
  std::size_t a = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, lo - 1));
  const std::size_t b = std::min(t_.size() - 1, static_cast<std::size_t>(hi));
  // Squared distances, one root at the end: this runs over a window of segments every tick.
  const auto squared = [](double dx, double dy) { return dx * dx + dy * dy; };
  double best = squared(x - x_[a], y - y_[a]);
  for (; a < b; ++a) {
    const double ex = x_[a + 1] - x_[a], ey = y_[a + 1] - y_[a];
    const double len2 = ex * ex + ey * ey;
    const double s =
        len2 > 0.0 ? std::clamp(((x - x_[a]) * ex + (y - y_[a]) * ey) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, squared(x - x_[a] - s * ex, y - y_[a] - s * ey));
  }
  return std::sqrt(best);
}

std::vector<TimedPose> parse_trajectory_csv(const std::string& text, const std::string& source) {
  const NumericRows rows = parse_numeric_csv(text, source, {"t", "x", "y", "yaw"});
  std::vector<TimedPose> poses;
  for (std::size_t i = 0; i < rows.values.size(); ++i) {
    const auto& v = rows.values[i];
    const std::string at = source + ":" + std::to_string(rows.lines[i]);
    if (!poses.empty() && !(v[0] > poses.back().t))
      throw InputError(at + ": column 't': times must increase strictly (" + format_double(v[0]) +
                       " after " + format_double(poses.back().t) + ")");
    if (std::abs(v[1]) > 1e7 || std::abs(v[2]) > 1e7 || std::abs(v[0]) > 1e7)
      throw InputError(at +
                       ": coordinates or time beyond 1e7: not a trajectory in metres and seconds");
    poses.push_back({v[0], v[1], v[2], v[3]});
  }
  if (poses.size() < 2)
    throw InputError(source + ": " + std::to_string(poses.size()) +
                     " trajectory rows; at least two are needed");
  return poses;
}

std::vector<TimedPose> read_trajectory_csv(const std::string& path) {
  return parse_trajectory_csv(read_file(path), path);
}

}  // namespace uneven::tracking
