#pragma once
/// Summary statistics of a run's per-pair figures (CONTRACT.md section 7: means and p95).
#include <algorithm>
#include <vector>

namespace uneven {

/// Arithmetic mean; 0 for an empty set.
inline double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

/// Linear-interpolated quantile q in [0, 1] (q = 0.5: median, 0.95: p95); 0 for an empty set.
inline double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace uneven
