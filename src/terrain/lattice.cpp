#include "uneven/terrain/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uneven::terrain {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Centres on an n x n grid over the unit cell (its corner included: a centre on a lattice point
// is the worst case of a small circle), headings over a quarter turn (the lattice repeats every
// quarter turn, the ellipse every half).
template <class Visit>
void for_each_position(double a, double b, int n, Visit&& visit) {
  const int reach = static_cast<int>(std::ceil(std::max(a, b))) + 1;
  for (int k = 0; k < n; ++k) {
    const double th = 0.5 * kPi * k / n, c = std::cos(th), s = std::sin(th);
    for (int iu = 0; iu < n; ++iu)
      for (int iv = 0; iv < n; ++iv) {
        const double u = static_cast<double>(iu) / n, v = static_cast<double>(iv) / n;
        int count = 0;
        for (int i = -reach; i <= reach + 1; ++i)
          for (int j = -reach; j <= reach + 1; ++j) {
            const double dx = i - u, dy = j - v;
            const double ex = (c * dx + s * dy) / a, ey = (-s * dx + c * dy) / b;
            count += ex * ex + ey * ey < 1.0;
          }
        visit(count);
      }
  }
}

}  // namespace

LatticeCounts lattice_counts(double pixel_m, double a, double b, int min_points) {
  LatticeCounts out;
  out.fewest = std::numeric_limits<int>::max();
  long total = 0, positions = 0, short_positions = 0;
  for_each_position(a / pixel_m, b / pixel_m, 24, [&](int count) {
    out.fewest = std::min(out.fewest, count);
    out.most = std::max(out.most, count);
    total += count;
    short_positions += count < min_points;
    ++positions;
  });
  out.mean = static_cast<double>(total) / static_cast<double>(positions);
  out.short_share = static_cast<double>(short_positions) / static_cast<double>(positions);
  return out;
}

double lattice_scale_for(double pixel_m, double a, double b, int min_points) {
  const auto holds = [&](double s) {
    int fewest = std::numeric_limits<int>::max();
    for_each_position(s * a / pixel_m, s * b / pixel_m, 24,
                      [&](int count) { fewest = std::min(fewest, count); });
    return fewest >= min_points;
  };
  if (holds(1.0)) return 1.0;
  // Bracket, then bisect: more area holds more points, so the count grows with s up to the
  // lattice's steps (a handful of pixels), which a bisection to 0.01 does not mind.
  double lo = 1.0, hi = 2.0;
  while (!holds(hi)) {
    lo = hi;
    hi *= 2.0;
  }
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace uneven::terrain
