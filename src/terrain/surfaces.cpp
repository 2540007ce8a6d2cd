#include "uneven/terrain/surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace uneven::terrain {

SurfaceLayers find_surface_layers(const std::vector<Point3>& points,
                                  const std::array<double, 4>& area, double cell_m, double gap_m) {
  SurfaceLayers out;
  out.gap_m = gap_m;
  double cell = std::max(cell_m, 1e-3);
  const double wx = std::max(area[1] - area[0], 1e-9), wy = std::max(area[3] - area[2], 1e-9);
  while (std::ceil(wx / cell) * std::ceil(wy / cell) > 4e6) cell *= 2.0;
  out.cell_m = cell;
  const auto nx = static_cast<std::int64_t>(std::ceil(wx / cell));
  const auto ny = static_cast<std::int64_t>(std::ceil(wy / cell));
  auto cell_of = [&](const Point3& p) -> std::int64_t {
    if (p.x < area[0] || p.x > area[1] || p.y < area[2] || p.y > area[3]) return -1;
    const auto i =
        std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>((p.x - area[0]) / cell));
    const auto j =
        std::min<std::int64_t>(ny - 1, static_cast<std::int64_t>((p.y - area[2]) / cell));
    return j * nx + i;
  };

  // Pass 1: each cell's z span.
  const auto cells = static_cast<std::size_t>(nx * ny);
  std::vector<float> lo(cells, std::numeric_limits<float>::infinity());
  std::vector<float> hi(cells, -std::numeric_limits<float>::infinity());
  for (const Point3& p : points) {
    const std::int64_t c = cell_of(p);
    if (c < 0) continue;
    lo[static_cast<std::size_t>(c)] = std::min(lo[static_cast<std::size_t>(c)], p.z);
    hi[static_cast<std::size_t>(c)] = std::max(hi[static_cast<std::size_t>(c)], p.z);
  }
  // Pass 2: the heights of the cells that span more than the gap.
  std::vector<std::int32_t> slot(cells, -1);
  std::vector<std::vector<float>> heights;
  std::vector<std::int64_t> slot_cell;
  for (std::size_t c = 0; c < cells; ++c) {
    if (lo[c] <= hi[c]) ++out.cells_with_points;
    if (hi[c] - lo[c] > gap_m) {
      slot[c] = static_cast<std::int32_t>(heights.size());
      heights.emplace_back();
      slot_cell.push_back(static_cast<std::int64_t>(c));
    }
  }
  if (heights.empty()) return out;
  for (const Point3& p : points) {
    const std::int64_t c = cell_of(p);
    if (c >= 0 && slot[static_cast<std::size_t>(c)] >= 0)
      heights[static_cast<std::size_t>(slot[static_cast<std::size_t>(c)])].push_back(p.z);
  }
  double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
  double l0 = INFINITY, l1 = -INFINITY, h0 = INFINITY, h1 = -INFINITY;
  for (std::size_t s = 0; s < heights.size(); ++s) {
    std::vector<float>& z = heights[s];
    std::sort(z.begin(), z.end());
    // The first gap ends the lowest cluster, the last gap starts the highest.
    std::size_t first_gap = z.size(), last_gap = 0;
    for (std::size_t k = 1; k < z.size(); ++k)
      if (z[k] - z[k - 1] > gap_m) {
        first_gap = std::min(first_gap, k);
        last_gap = k;
      }
    if (first_gap == z.size()) continue;  // a steep but continuous surface
    ++out.cells_layered;
    const auto i = slot_cell[s] % nx, j = slot_cell[s] / nx;
    bx0 = std::min(bx0, area[0] + static_cast<double>(i) * cell);
    bx1 = std::max(bx1, std::min(area[1], area[0] + static_cast<double>(i + 1) * cell));
    by0 = std::min(by0, area[2] + static_cast<double>(j) * cell);
    by1 = std::max(by1, std::min(area[3], area[2] + static_cast<double>(j + 1) * cell));
    l0 = std::min(l0, static_cast<double>(z.front()));
    l1 = std::max(l1, static_cast<double>(z[first_gap - 1]));
    h0 = std::min(h0, static_cast<double>(z[last_gap]));
    h1 = std::max(h1, static_cast<double>(z.back()));
  }
  if (out.cells_layered > 0) {
    out.box = {bx0, bx1, by0, by1};
    out.lowest_z = {l0, l1};
    out.highest_z = {h0, h1};
  }
  return out;
}

}  // namespace uneven::terrain
