#include "uneven/mapping/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uneven/core/error.hpp"

namespace uneven::mapping {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

SurfaceGrid::SurfaceGrid(const TerrainMap& map, const SurfaceOptions& options) : options_(options) {
  const GridSpec& s = map.spec();
  x_min_ = s.x_min;
  y_min_ = s.y_min;
  nx_ = std::max(1, static_cast<int>(std::floor(s.nx * s.xy_resolution / options.cell_m)));
  ny_ = std::max(1, static_cast<int>(std::floor(s.ny * s.xy_resolution / options.cell_m)));
  heights_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), kNaN);
  // Four opposite yaws: the fit's forward offset cancels in their mean.
  const int ks[4] = {0, s.nyaw / 4, s.nyaw / 2, (3 * s.nyaw) / 4};
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) {
      const Eigen::Vector2d c = centre(i, j);
      const int ix = std::clamp(static_cast<int>((c.x() - s.x_min) / s.xy_resolution), 0, s.nx - 1);
      const int iy = std::clamp(static_cast<int>((c.y() - s.y_min) / s.xy_resolution), 0, s.ny - 1);
      double sum = 0.0;
      int n = 0;
      const bool free_unknown = options.unknown == config::UnknownPolicy::kFree;
      for (int k : ks) {
        if (!free_unknown && map.cell_unknown(ix, iy, k)) continue;
        sum += map.cell(ix, iy, k).z;
        ++n;
      }
      if (n > 0) heights_[idx(i, j)] = sum / n;
    }
  derive();
}

SurfaceGrid::SurfaceGrid(double x_min, double y_min, int nx, int ny, std::vector<double> heights,
                         const SurfaceOptions& options)
    : x_min_(x_min),
      y_min_(y_min),
      nx_(nx),
      ny_(ny),
      options_(options),
      heights_(std::move(heights)) {
  if (nx < 1 || ny < 1 || heights_.size() != static_cast<std::size_t>(nx) * ny)
    throw InputError("surface grid: expected nx * ny heights");
  derive();
}

bool SurfaceGrid::cell_of(double x, double y, int& i, int& j) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const double fx = (x - x_min_) / options_.cell_m, fy = (y - y_min_) / options_.cell_m;
  if (fx < 0.0 || fy < 0.0 || fx > nx_ || fy > ny_) return false;
  i = std::min(nx_ - 1, static_cast<int>(fx));
  j = std::min(ny_ - 1, static_cast<int>(fy));
  return true;
}

void SurfaceGrid::derive() {
  const std::size_t n = heights_.size();
  const double cell = options_.cell_m;
  voxels_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    if (heights_[k] == heights_[k])
      voxels_[k] = static_cast<long>(std::floor(heights_[k] / options_.voxel_m));

  // Travel cost from second differences of the surface along x and along y.
  cost_.assign(n, 0.0);
  for (int i = 1; i + 1 < nx_; ++i)
    for (int j = 1; j + 1 < ny_; ++j) {
      if (!ground(i, j) || !ground(i - 1, j) || !ground(i + 1, j) || !ground(i, j - 1) ||
          !ground(i, j + 1))
        continue;
      const double h = height(i, j);
      const double dx = std::abs(height(i + 1, j) - 2.0 * h + height(i - 1, j));
      const double dy = std::abs(height(i, j + 1) - 2.0 * h + height(i, j - 1));
      double c = options_.cost_scale * ((dx - options_.voxel_m) + (dy - options_.voxel_m));
      if (c < options_.cost_floor) c = 0.0;
      cost_[idx(i, j)] = std::min(c, options_.cost_cap);
    }

  // Penalty field: each cost spread as a cone of radius R, the largest one wins.
  field_.assign(n, 0.0);
  const double radius = options_.field_radius_m;
  const int reach = static_cast<int>(std::ceil(radius / cell));
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) {
      const double c = cost(i, j);
      if (c <= 0.0) continue;
      for (int a = std::max(0, i - reach); a <= std::min(nx_ - 1, i + reach); ++a)
        for (int b = std::max(0, j - reach); b <= std::min(ny_ - 1, j + reach); ++b) {
          const double d = cell * std::hypot(a - i, b - j);
          if (d >= radius) continue;
          double& f = field_[idx(a, b)];
          f = std::max(f, c * (radius - d) / radius);
        }
    }

  // Obstacles and the distance to them, capped at the clearance.
  obstacle_.assign(n, 0);
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) {
      bool wall = !ground(i, j);
      for (int a = std::max(0, i - 1); !wall && a <= std::min(nx_ - 1, i + 1); ++a)
        for (int b = std::max(0, j - 1); !wall && b <= std::min(ny_ - 1, j + 1); ++b)
          wall = ground(a, b) && voxel(i, j) - voxel(a, b) >= 2;
      obstacle_[idx(i, j)] = wall ? 1 : 0;
    }
  const double cap = options_.clearance_m;
  distance_.assign(n, cap);
  const int dreach = static_cast<int>(std::ceil(cap / cell));
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < ny_; ++j) {
      if (!obstacle(i, j)) continue;
      for (int a = std::max(0, i - dreach); a <= std::min(nx_ - 1, i + dreach); ++a)
        for (int b = std::max(0, j - dreach); b <= std::min(ny_ - 1, j + dreach); ++b) {
          double& d = distance_[idx(a, b)];
          d = std::min(d, cell * std::hypot(a - i, b - j));
        }
    }
}

double SurfaceGrid::bilinear(const std::vector<double>& v, double x, double y,
                             Eigen::Vector2d* grad) const {
  const double cell = options_.cell_m;
  // Coordinates in units of cells, relative to the centre of cell (0, 0).
  double fx = (x - x_min_) / cell - 0.5, fy = (y - y_min_) / cell - 0.5;
  bool clamped_x = false, clamped_y = false;
  if (fx < 0.0 || fx > nx_ - 1) {
    fx = std::clamp(fx, 0.0, static_cast<double>(nx_ - 1));
    clamped_x = true;
  }
  if (fy < 0.0 || fy > ny_ - 1) {
    fy = std::clamp(fy, 0.0, static_cast<double>(ny_ - 1));
    clamped_y = true;
  }
  const int i0 = std::min(static_cast<int>(fx), std::max(0, nx_ - 2));
  const int j0 = std::min(static_cast<int>(fy), std::max(0, ny_ - 2));
  const int i1 = std::min(i0 + 1, nx_ - 1), j1 = std::min(j0 + 1, ny_ - 1);
  const double u = fx - i0, w = fy - j0;
  const double v00 = v[idx(i0, j0)], v10 = v[idx(i1, j0)], v01 = v[idx(i0, j1)],
               v11 = v[idx(i1, j1)];
  if (grad) {
    (*grad).x() = clamped_x || i1 == i0 ? 0.0 : ((1 - w) * (v10 - v00) + w * (v11 - v01)) / cell;
    (*grad).y() = clamped_y || j1 == j0 ? 0.0 : ((1 - u) * (v01 - v00) + u * (v11 - v10)) / cell;
  }
  return (1 - u) * (1 - w) * v00 + u * (1 - w) * v10 + (1 - u) * w * v01 + u * w * v11;
}

double SurfaceGrid::field_at(double x, double y, Eigen::Vector2d* grad) const {
  return bilinear(field_, x, y, grad);
}

double SurfaceGrid::distance_at(double x, double y, Eigen::Vector2d* grad) const {
  return bilinear(distance_, x, y, grad);
}

double SurfaceGrid::height_at(double x, double y) const {
  int ci, cj;
  if (!cell_of(x, y, ci, cj)) return kNaN;
  const double cell = options_.cell_m;
  const double fx = std::clamp((x - x_min_) / cell - 0.5, 0.0, static_cast<double>(nx_ - 1));
  const double fy = std::clamp((y - y_min_) / cell - 0.5, 0.0, static_cast<double>(ny_ - 1));
  const int i0 = std::min(static_cast<int>(fx), std::max(0, nx_ - 2));
  const int j0 = std::min(static_cast<int>(fy), std::max(0, ny_ - 2));
  const double u = fx - i0, w = fy - j0;
  double sum = 0.0, weight = 0.0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const int i = std::min(i0 + a, nx_ - 1), j = std::min(j0 + b, ny_ - 1);
      if (!ground(i, j)) continue;
      const double wt = (a ? u : 1 - u) * (b ? w : 1 - w);
      sum += wt * height(i, j);
      weight += wt;
    }
  if (weight > 1e-12) return sum / weight;
  return ground(ci, cj) ? height(ci, cj) : kNaN;
}

}  // namespace uneven::mapping
