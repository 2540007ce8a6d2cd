#include "uneven/core/path.hpp"

#include <cmath>

namespace uneven {

double path_length(const Path& path) {
  double s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    s += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return s;
}

std::vector<PathSegment> split_at_cusps(const Path& path) {
  std::vector<PathSegment> out;
  if (path.empty()) return out;
  Pose2 prev = path.front();
  out.push_back({{prev}, 1});
  int last_dir = 0;  // direction of the previous non-zero step; 0 before the first
  for (std::size_t i = 1; i < path.size(); ++i) {
    Pose2 cur = path[i];
    cur.yaw = prev.yaw + wrap_angle(cur.yaw - prev.yaw);
    const double dx = cur.x - prev.x, dy = cur.y - prev.y;
    const double mid = 0.5 * (prev.yaw + cur.yaw);
    const double along = dx * std::cos(mid) + dy * std::sin(mid);
    int dir = last_dir;
    if (std::hypot(dx, dy) > 1e-12) dir = along >= 0.0 ? 1 : -1;
    if (last_dir == 0 && dir != 0) {
      out.back().direction = dir;
    } else if (dir != last_dir) {
      out.push_back({{prev}, dir});  // a cusp at prev
    }
    if (dir != 0) last_dir = dir;
    out.back().poses.push_back(cur);
    prev = cur;
  }
  // A stretch shorter than kMinStretchM is not worth a stop: the optimiser cannot shape it
  // (desert pair 12 stalled on a 1.4 cm nudge before its reverse), so it joins the stretch
  // before, and stretches of the same direction that then meet are joined. The back end's own
  // constraints keep the merged stretch traversable.
  std::vector<PathSegment> merged;
  for (PathSegment& seg : out) {
    const bool tiny = path_length(seg.poses) < kMinStretchM;
    if (!merged.empty() && (tiny || seg.direction == merged.back().direction)) {
      merged.back().poses.insert(merged.back().poses.end(), seg.poses.begin() + 1, seg.poses.end());
    } else {
      merged.push_back(std::move(seg));
    }
  }
  if (merged.size() > 1 && path_length(merged.front().poses) < kMinStretchM) {
    // A tiny first stretch joins the one after it.
    merged[1].poses.insert(merged[1].poses.begin(), merged[0].poses.begin(),
                           merged[0].poses.end() - 1);
    merged.erase(merged.begin());
  }
  return merged;
}

double reverse_length(const Path& path) {
  double m = 0.0;
  for (const PathSegment& stretch : split_at_cusps(path))
    if (stretch.direction < 0) m += path_length(stretch.poses);
  return m;
}

}  // namespace uneven
