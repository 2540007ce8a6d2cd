#include "uneven/mapping/query.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "uneven/core/types.hpp"

namespace uneven::mapping {

bool TerrainMap::blocked(const CellValue& v, std::uint8_t flag, const config::LimitsConfig& limits,
                         config::UnknownPolicy unknown) {
  const double c2 = 1.0 - double(v.a) * v.a - double(v.b) * v.b;  // c >= c_min <=> c^2 >= c_min^2
  return c2 < limits.c_min * limits.c_min || v.sigma > limits.sigma_max ||
         ((flag & kUnknown) && unknown == config::UnknownPolicy::kOccupied);
}

TerrainMap::TerrainMap(PoseMap map, const config::LimitsConfig& limits,
                       config::UnknownPolicy unknown)
    : spec_(map.spec()), map_(std::move(map)), limits_(limits), unknown_(unknown) {
  const GridSpec& g = spec_;
  const std::size_t n = static_cast<std::size_t>(g.cell_count());
  occupancy_.assign(n, 0);
  column_blocked_.assign(static_cast<std::size_t>(g.nx) * g.ny, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool b = blocked(map_.cells()[i], map_.flags()[i], limits_, unknown_);
    occupancy_[i] = b ? 1 : 0;
    if (b) column_blocked_[i / static_cast<std::size_t>(g.nyaw)] = 1;
  }
  label_regions();
}

TerrainMap::TerrainMap(TiledSource source, const config::LimitsConfig& limits,
                       config::UnknownPolicy unknown)
    : spec_(source.spec), limits_(limits), unknown_(unknown) {
  // Values captured, not `this`: the store needs nothing else of the map.
  source.options.blocked = [limits, unknown](const CellValue& v, std::uint8_t flag) {
    return blocked(v, flag, limits, unknown);
  };
  tiles_ = std::make_shared<const TileStore>(source.points, source.spec, source.mapping,
                                             std::move(source.options));
}

bool TerrainMap::tiled_column_traversable(int ix, int iy) const {
  for (int k = 0; k < spec_.nyaw; ++k)
    if (!cell_traversable(ix, iy, k)) return false;
  return true;
}

const PoseMap& TerrainMap::pose_map() const {
  assert(!tiles_ && "a tiled map has no whole grid in memory");
  return map_;
}

bool TerrainMap::column_traversable_probe(int ix, int iy) const {
  if (!tiles_) return column_traversable(ix, iy);
  thread_local std::vector<CellValue> cells;
  thread_local std::vector<std::uint8_t> flags;
  cells.resize(static_cast<std::size_t>(spec_.nyaw));
  flags.resize(static_cast<std::size_t>(spec_.nyaw));
  tiles_->fit_column(ix, iy, cells.data(), flags.data());
  for (int k = 0; k < spec_.nyaw; ++k)
    if (blocked(cells[k], flags[k], limits_, unknown_)) return false;
  return true;
}

void TerrainMap::label_regions() {
  // 8-connected regions of the xy cells free at some yaw. A path's poses each lie on a cell
  // free at their yaw, and the motion checks visit every cell between samples, so a path never
  // leaves its region: different regions mean that no path exists (a conservative test).
  const GridSpec& g = spec_;
  const std::size_t cols = static_cast<std::size_t>(g.nx) * g.ny;
  const std::size_t nyaw = static_cast<std::size_t>(g.nyaw);
  std::vector<std::uint8_t> some_free(cols, 0);
  for (std::size_t c = 0; c < cols; ++c)
    for (std::size_t k = 0; k < nyaw && !some_free[c]; ++k)
      some_free[c] = occupancy_[c * nyaw + k] == 0;
  region_.assign(cols, -1);
  std::vector<std::int64_t> stack;
  std::int32_t next = 0;
  for (std::size_t s = 0; s < cols; ++s) {
    if (!some_free[s] || region_[s] >= 0) continue;
    region_[s] = next;
    stack.assign(1, static_cast<std::int64_t>(s));
    while (!stack.empty()) {
      const std::int64_t c = stack.back();
      stack.pop_back();
      const int ix = static_cast<int>(c / g.ny), iy = static_cast<int>(c % g.ny);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
          const std::size_t k = static_cast<std::size_t>(jx) * g.ny + jy;
          if (!some_free[k] || region_[k] >= 0) continue;
          region_[k] = next;
          stack.push_back(static_cast<std::int64_t>(k));
        }
    }
    ++next;
  }
}

int TerrainMap::region(double x, double y) const {
  const GridSpec& g = spec_;
  if (!std::isfinite(x) || !std::isfinite(y) || !g.contains(x, y)) return -1;
  if (tiles_) return kRegionUnknown;
  const int ix = std::min(g.nx - 1, static_cast<int>((x - g.x_min) / g.xy_resolution));
  const int iy = std::min(g.ny - 1, static_cast<int>((y - g.y_min) / g.xy_resolution));
  return region_[static_cast<std::size_t>(ix) * g.ny + iy];
}

TerrainMap::Fractions TerrainMap::fractions() const {
  Fractions f;
  const int nyaw = spec_.nyaw;
  std::size_t cells = 0, blocked_cells = 0, unknown = 0, ground_cols = 0, free_cols = 0, cols = 0;
  std::size_t unknown_on_ground = 0;
  auto count_column = [&](const CellValue* v, const std::uint8_t* fl) {
    bool ground = false, column_free = true;
    std::size_t column_unknown = 0;
    for (int k = 0; k < nyaw; ++k) {
      const bool u = (fl[k] & kUnknown) != 0;
      const bool b = blocked(v[k], fl[k], limits_, unknown_);
      column_unknown += u;
      blocked_cells += !u && b;
      ground = ground || !u;
      column_free = column_free && !b;
    }
    unknown += column_unknown;
    if (ground) unknown_on_ground += column_unknown;
    cells += static_cast<std::size_t>(nyaw);
    ground_cols += ground;
    free_cols += column_free;
    ++cols;
  };
  if (!tiles_) {
    const std::size_t n = static_cast<std::size_t>(spec_.nx) * spec_.ny;
    for (std::size_t c = 0; c < n; ++c)
      count_column(&map_.cells()[c * nyaw], &map_.flags()[c * nyaw]);
  } else {
    // A lattice of about 4096 xy cells over the whole map: shares within about 1.5 points (one
    // standard error of a share near 50 %), at a few tens of milliseconds.
    const int side = 64;
    const int sx = std::max(1, spec_.nx / side), sy = std::max(1, spec_.ny / side);
    std::vector<CellValue> v(static_cast<std::size_t>(nyaw));
    std::vector<std::uint8_t> fl(static_cast<std::size_t>(nyaw));
    for (int ix = sx / 2; ix < spec_.nx; ix += sx)
      for (int iy = sy / 2; iy < spec_.ny; iy += sy) {
        tiles_->fit_column(ix, iy, v.data(), fl.data());
        count_column(v.data(), fl.data());
      }
    f.sampled_columns = static_cast<std::int64_t>(cols);
  }
  if (cells == 0) return f;
  f.blocked = double(blocked_cells) / double(cells);
  f.unknown = double(unknown) / double(cells);
  f.free = 1.0 - f.blocked - f.unknown;
  f.free_columns = double(free_cols) / double(cols);
  f.ground_columns = double(ground_cols) / double(cols);
  if (ground_cols > 0)
    f.unknown_on_ground = double(unknown_on_ground) / double(ground_cols * std::size_t(nyaw));
  return f;
}

bool TerrainMap::xy_cell(double x, double y, int& ix, int& iy) const {
  const GridSpec& g = spec_;
  if (!std::isfinite(x) || !std::isfinite(y) || !g.contains(x, y)) return false;
  ix = std::min(g.nx - 1, static_cast<int>((x - g.x_min) / g.xy_resolution));
  iy = std::min(g.ny - 1, static_cast<int>((y - g.y_min) / g.xy_resolution));
  return true;
}

bool TerrainMap::traversable(double x, double y, double yaw) const {
  int ix = 0, iy = 0;
  return std::isfinite(yaw) && xy_cell(x, y, ix, iy) &&
         cell_traversable(ix, iy, spec_.yaw_cell(yaw));
}

bool TerrainMap::cell_valid(double x, double y, double yaw, bool standstill) const {
  int ix = 0, iy = 0;
  if (!std::isfinite(yaw) || !xy_cell(x, y, ix, iy)) return false;
  const int k = spec_.yaw_cell(yaw);
  // One lookup for the occupancy and the values (a tiled map's cell_at fits it once).
  const CellValue* v = nullptr;
  bool blocked = false;
  if (tiles_) {
    std::size_t i = 0;
    const Tile& t = tiles_->cell_at(ix, iy, k, i);
    blocked = t.occupancy[i] != 0;
    v = &t.cells[i];
  } else {
    blocked = occupancy_[static_cast<std::size_t>(spec_.index(ix, iy, k))] != 0;
    v = &map_.at(ix, iy, k);
  }
  if (blocked) return false;
  return !standstill || gravity_along_body(v->a, v->b, yaw) <= limits_.a_lon_mps2;
}

bool TerrainMap::traversable_any_yaw(double x, double y) const {
  int ix = 0, iy = 0;
  return xy_cell(x, y, ix, iy) && column_traversable(ix, iy);
}

namespace {

/// Interpolation position along one axis of cell centres: lower index, fraction, and d(frac)/d(q).
struct Axis {
  int i0, i1;
  double f, df;
};

/// Non-periodic axis: constant outside the outermost centres (zero derivative there).
Axis clamp_axis(double q, double origin, double res, int n) {
  const double u = (q - origin) / res - 0.5;
  if (n == 1 || u <= 0.0) return {0, 0, 0.0, 0.0};
  if (u >= n - 1) return {n - 1, n - 1, 0.0, 0.0};
  const int i0 = static_cast<int>(std::floor(u));
  return {i0, i0 + 1, u - i0, 1.0 / res};
}

Axis ring_axis(double yaw, double origin, double res, int n) {
  double u = (yaw - origin) / res - 0.5;
  if (u < 0.0 || u >= n) u -= n * std::floor(u / n);  // onto [0, n); no fmod on the common path
  int i0 = static_cast<int>(std::floor(u));
  if (i0 >= n) i0 = n - 1;  // rounding at the top
  if (i0 < 0) i0 = 0;
  return {i0, (i0 + 1) % n, u - i0, 1.0 / res};
}

/// The interpolation axes of a pose; false off the map or not finite.
bool locate(const GridSpec& g, double x, double y, double yaw, Axis& ax, Axis& ay, Axis& at) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw) || !g.contains(x, y))
    return false;
  ax = clamp_axis(x, g.x_min, g.xy_resolution, g.nx);
  ay = clamp_axis(y, g.y_min, g.xy_resolution, g.ny);
  at = g.yaw_periodic ? ring_axis(yaw, g.yaw_min, g.yaw_resolution, g.nyaw)
                      : clamp_axis(wrap_angle(yaw), g.yaw_min, g.yaw_resolution, g.nyaw);
  return true;
}

/// Trilinear interpolation of the channels (z, sigma, a, b) of the eight corners in factorised
/// form, yaw first, then y, then x: 7 lerps per channel, and with Partials the three partial
/// derivatives from 4 differences more (instead of 8 weighted corner sums each). Clamped axes
/// have i0 == i1 and df == 0, so their differences vanish. sample() and interpolate() share it,
/// so their values are the same to the bit.
template <bool Partials, class Corner>
void blend_corners(Corner&& corner, const Axis& ax, const Axis& ay, const Axis& at, double v[4],
                   double dvx[4] = nullptr, double dvy[4] = nullptr, double dvt[4] = nullptr) {
  double e[2][2][4], et[2][2][4];  // along yaw: value, d/dyaw
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const CellValue& c0 = corner(i, j, 0);
      const CellValue& c1 = corner(i, j, 1);
      const double lo[4] = {c0.z, c0.sigma, c0.a, c0.b};
      const double hi[4] = {c1.z, c1.sigma, c1.a, c1.b};
      for (int q = 0; q < 4; ++q) {
        const double d = hi[q] - lo[q];
        e[i][j][q] = lo[q] + at.f * d;
        if constexpr (Partials) et[i][j][q] = at.df * d;
      }
    }
  for (int q = 0; q < 4; ++q) {
    double f[2], fdy[2], fdt[2];  // along y, per x index
    for (int i = 0; i < 2; ++i) {
      const double d = e[i][1][q] - e[i][0][q];
      f[i] = e[i][0][q] + ay.f * d;
      if constexpr (Partials) {
        fdy[i] = ay.df * d;
        fdt[i] = et[i][0][q] + ay.f * (et[i][1][q] - et[i][0][q]);
      }
    }
    v[q] = f[0] + ax.f * (f[1] - f[0]);
    if constexpr (Partials) {
      dvx[q] = ax.df * (f[1] - f[0]);
      dvy[q] = fdy[0] + ax.f * (fdy[1] - fdy[0]);
      dvt[q] = fdt[0] + ax.f * (fdt[1] - fdt[0]);
    }
  }
}

}  // namespace

// One accumulation instantiated twice: for the whole grid (cells read in place) and for tiles
// (the eight cells fetched together, one lookup per distinct tile).
template <class Visit>
void TerrainMap::visit_corners(const int xs[2], const int ys[2], const int ts[2],
                               Visit&& visit) const {
  if (tiles_) {
    CellValue c8[8];
    tiles_->corners(xs, ys, ts, c8);
    visit([&](int i, int j, int k) -> const CellValue& { return c8[(i * 2 + j) * 2 + k]; });
  } else {
    visit([&](int i, int j, int k) -> const CellValue& { return map_.at(xs[i], ys[j], ts[k]); });
  }
}

bool TerrainMap::sample(double x, double y, double yaw, TerrainSample& s) const {
  return sample(x, y, yaw, std::cos(yaw), std::sin(yaw), s);
}

bool TerrainMap::sample(double x, double y, double yaw, double cos_yaw, double sin_yaw,
                        TerrainSample& s) const {
  Axis ax, ay, at;
  if (!locate(spec_, x, y, yaw, ax, ay, at)) return false;
  double v[4], dvx[4], dvy[4], dvt[4];
  const int xs[2] = {ax.i0, ax.i1}, ys[2] = {ay.i0, ay.i1}, ts[2] = {at.i0, at.i1};
  visit_corners(xs, ys, ts,
                [&](auto&& corner) { blend_corners<true>(corner, ax, ay, at, v, dvx, dvy, dvt); });
  s.z = v[0];
  s.sigma = v[1];
  s.a = v[2];
  s.b = v[3];
  s.d_z = {dvx[0], dvy[0], dvt[0]};
  s.d_sigma = {dvx[1], dvy[1], dvt[1]};
  s.d_a = {dvx[2], dvy[2], dvt[2]};
  s.d_b = {dvx[3], dvy[3], dvt[3]};
  terrain_factors(cos_yaw, sin_yaw, s);
  return true;
}

bool TerrainMap::interpolate(double x, double y, double yaw, double& sigma, double& a,
                             double& b) const {
  Axis ax, ay, at;
  if (!locate(spec_, x, y, yaw, ax, ay, at)) return false;
  const int xs[2] = {ax.i0, ax.i1}, ys[2] = {ay.i0, ay.i1}, ts[2] = {at.i0, at.i1};
  double v[4];
  visit_corners(xs, ys, ts, [&](auto&& corner) { blend_corners<false>(corner, ax, ay, at, v); });
  sigma = v[1];
  a = v[2];
  b = v[3];
  return true;
}

double TerrainMap::gravity_along_body(double a, double b, double yaw) {
  // sin vphi_x = -t c / sqrt(1 - t^2) with t = a cos(yaw) + b sin(yaw) (terrain_factors).
  const double t = a * std::cos(yaw) + b * std::sin(yaw);
  const double c = std::sqrt(std::max(0.0, 1.0 - a * a - b * b));
  const double q = std::sqrt(std::max(1e-8, 1.0 - t * t));
  return kGravity * std::abs(t) * c / q;
}

bool TerrainMap::interpolated_traversable(double x, double y, double yaw, bool standstill) const {
  double sigma, a, b;
  if (!interpolate(x, y, yaw, sigma, a, b)) return false;
  return sigma <= limits_.sigma_max && 1.0 - a * a - b * b >= limits_.c_min * limits_.c_min &&
         (!standstill || gravity_along_body(a, b, yaw) <= limits_.a_lon_mps2);
}

bool TerrainMap::can_stand(double x, double y, double yaw, double* gravity_along) const {
  double sigma, a, b;
  if (!interpolate(x, y, yaw, sigma, a, b)) return false;
  const double along = gravity_along_body(a, b, yaw);
  if (gravity_along) *gravity_along = along;
  return along <= limits_.a_lon_mps2;
}

void terrain_factors(double yaw, TerrainSample& s) {
  terrain_factors(std::cos(yaw), std::sin(yaw), s);
}

void terrain_factors(double ct, double st, TerrainSample& s) {
  // Floors keep every square root and division finite even for a vertical normal; the
  // traversability limit (c_min) is far above them.
  constexpr double kMinC2 = 1e-8;
  const double ab2 = s.a * s.a + s.b * s.b;
  double c2 = 1.0 - ab2;
  Eigen::Vector3d d_c2 = -2.0 * (s.a * s.d_a + s.b * s.d_b);
  if (c2 < kMinC2) {
    c2 = kMinC2;
    d_c2.setZero();
  }
  s.c = std::sqrt(c2);
  s.d_c = d_c2 * (0.5 / s.c);
  // t = a cos(yaw) + b sin(yaw), s' = a sin(yaw) - b cos(yaw); both depend on yaw explicitly.
  const double t = s.a * ct + s.b * st;
  const double sv = s.a * st - s.b * ct;
  const Eigen::Vector3d d_t = s.d_a * ct + s.d_b * st + Eigen::Vector3d(0.0, 0.0, -sv);
  const Eigen::Vector3d d_sv = s.d_a * st - s.d_b * ct + Eigen::Vector3d(0.0, 0.0, t);
  // 1 - t^2 = c^2 + s'^2 >= c^2 > 0.
  const double q2 = std::max(1.0 - t * t, kMinC2);
  const double q = std::sqrt(q2), inv_q = 1.0 / q, inv_q2 = inv_q * inv_q;
  // d q = d(q^2) / (2 q) = -t d_t / q where 1 - t^2 is above the floor.
  const Eigen::Vector3d d_q =
      (1.0 - t * t) > kMinC2 ? Eigen::Vector3d(-t * inv_q * d_t) : Eigen::Vector3d::Zero();
  s.cos_phi_x = q;
  s.d_cos_phi_x = d_q;
  s.cos_phi_y = s.c * inv_q;
  s.d_cos_phi_y = (s.d_c * q - s.c * d_q) * inv_q2;
  s.sin_vphi_x = -t * s.c * inv_q;
  s.d_sin_vphi_x = -((d_t * s.c + t * s.d_c) * q - t * s.c * d_q) * inv_q2;
  s.sin_vphi_y = sv * inv_q;
  s.d_sin_vphi_y = (d_sv * q - sv * d_q) * inv_q2;
  s.cos_xi = s.c;
  s.d_cos_xi = s.d_c;
}

}  // namespace uneven::mapping
