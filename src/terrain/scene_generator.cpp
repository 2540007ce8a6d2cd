#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "raster_io.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/progress.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::terrain {

namespace {
const std::pair<const char*, SceneKind> kKinds[] = {{"hills", SceneKind::kHills},
                                                    {"crater", SceneKind::kCrater},
                                                    {"ramps", SceneKind::kRamps},
                                                    {"rough", SceneKind::kRough},
                                                    {"plane", SceneKind::kPlane}};

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
}  // namespace

SceneKind parse_scene_kind(const std::string& name) {
  for (const auto& [n, k] : kKinds)
    if (name == n) return k;
  throw InputError("--kind " + name + ": expected one of hills, crater, ramps, rough, plane");
}

const char* scene_kind_name(SceneKind kind) {
  for (const auto& [n, k] : kKinds)
    if (kind == k) return n;
  return "?";
}

std::vector<std::string> scene_kind_names() {
  std::vector<std::string> v;
  for (const auto& [n, k] : kKinds) v.push_back(n);
  return v;
}

SceneSurface::SceneSurface(const SceneOptions& o) : options_(o) {
  Rng rng(scene_surface_seed(o.seed, static_cast<std::uint64_t>(o.kind)));
  const double half = 0.5 * o.size_m;
  switch (o.kind) {
    case SceneKind::kHills: {
      // Gaussian hills; the steepest slope of one is 0.61 h / w, so the taller narrow ones exceed
      // the default 36.9 degree limit (c_min 0.8) on their flanks while most ground stays
      // traversable but tilted.
      const int n = 6 + static_cast<int>(o.size_m * o.size_m / 12.0);
      for (int i = 0; i < n; ++i)
        bumps_.push_back({rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(0.2, 0.9),
                          rng.uniform(0.5, 1.3)});
      break;
    }
    case SceneKind::kRough: {
      // Gravel patches: centres and radii.
      const int n = 4 + static_cast<int>(o.size_m * o.size_m / 10.0);
      for (int i = 0; i < n; ++i)
        bumps_.push_back({rng.uniform(-half, half), rng.uniform(-half, half),
                          rng.uniform(0.015, 0.04), rng.uniform(0.3, 0.8)});
      break;
    }
    case SceneKind::kRamps: {
      // Ramps (slope along x or y) and steps, placed on a coarse lattice so they do not overlap.
      for (double cx = -half + 1.5; cx < half - 1.0; cx += 3.0)
        for (double cy = -half + 1.5; cy < half - 1.0; cy += 3.0)
          bumps_.push_back({cx + rng.uniform(-0.3, 0.3), cy + rng.uniform(-0.3, 0.3),
                            rng.uniform(0.15, 0.35), std::floor(rng.uniform(0.0, 4.0))});
      break;
    }
    default:
      break;
  }
  // Reach of one feature [m]: a Gaussian hill is below 1e-14 m beyond 8 widths (w <= 1.3), a
  // gravel patch ends at its radius, a ramp or step within 1.2 m along and 0.8 m across.
  double reach = 0.0;
  if (o.kind == SceneKind::kHills)
    for (const auto& b : bumps_) reach = std::max(reach, 8.0 * b.w);
  else if (o.kind == SceneKind::kRough)
    for (const auto& b : bumps_) reach = std::max(reach, b.w);
  else if (o.kind == SceneKind::kRamps)
    reach = 1.5;
  if (bumps_.empty()) return;
  cell_ = std::max(reach, 0.5);
  origin_ = -half - reach;
  cells_ = std::max(1, static_cast<int>(std::ceil((o.size_m + 2.0 * reach) / cell_)));
  near_.assign(static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_), {});
  for (int i = 0; i < static_cast<int>(bumps_.size()); ++i) {
    const Bump& b = bumps_[static_cast<std::size_t>(i)];
    const int x0 = std::max(0, static_cast<int>(std::floor((b.x - reach - origin_) / cell_)));
    const int x1 =
        std::min(cells_ - 1, static_cast<int>(std::floor((b.x + reach - origin_) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.y - reach - origin_) / cell_)));
    const int y1 =
        std::min(cells_ - 1, static_cast<int>(std::floor((b.y + reach - origin_) / cell_)));
    for (int cx = x0; cx <= x1; ++cx)
      for (int cy = y0; cy <= y1; ++cy)
        near_[static_cast<std::size_t>(cx) * static_cast<std::size_t>(cells_) +
              static_cast<std::size_t>(cy)]
            .push_back(i);
  }
}

const std::vector<int>& SceneSurface::bumps_near(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_) / cell_));
  const int cy = static_cast<int>(std::floor((y - origin_) / cell_));
  if (near_.empty() || cx < 0 || cy < 0 || cx >= cells_ || cy >= cells_) return none_;
  return near_[static_cast<std::size_t>(cx) * static_cast<std::size_t>(cells_) +
               static_cast<std::size_t>(cy)];
}

double SceneSurface::height(double x, double y) const {
  switch (options_.kind) {
    case SceneKind::kPlane:
      return std::tan(options_.tilt_rad) * x;
    case SceneKind::kHills: {
      double z = 0.05 * std::sin(0.7 * x) * std::cos(0.5 * y);
      for (const int i : bumps_near(x, y)) {
        const Bump& b = bumps_[static_cast<std::size_t>(i)];
        const double d2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
        z += b.h * std::exp(-d2 / (2.0 * b.w * b.w));
      }
      return z;
    }
    case SceneKind::kCrater: {
      // A bowl of radius R with a raised rim, on gently undulating ground.
      const double r = std::hypot(x, y);
      const double R = 0.3 * options_.size_m;
      const double rim = 0.35 * std::exp(-std::pow((r - R) / (0.12 * options_.size_m), 2.0));
      const double bowl = r < R ? -0.5 * (1.0 - (r / R) * (r / R)) : 0.0;
      return rim + bowl + 0.03 * std::sin(0.9 * x + 0.4 * y);
    }
    case SceneKind::kRamps: {
      double z = 0.0;
      for (const int i : bumps_near(x, y)) {
        const Bump& b = bumps_[static_cast<std::size_t>(i)];
        const double u = x - b.x, v = y - b.y;
        const int type = static_cast<int>(b.w);  // 0,1 ramps along x / y; 2,3 steps along x / y
        const double along = (type % 2 == 0) ? u : v, across = (type % 2 == 0) ? v : u;
        if (std::abs(across) > 0.8) continue;
        if (type < 2) {
          // 1.2 m long incline up to a 0.6 m plateau, then down again.
          z += b.h * smoothstep(-1.2, -0.3, along) * (1.0 - smoothstep(0.3, 1.2, along));
        } else {
          // A sharp step: a 2 cm transition, steep enough to be untraversable.
          z += 0.5 * b.h * smoothstep(-0.01, 0.01, along) * (1.0 - smoothstep(0.6, 0.62, along));
        }
      }
      return z;
    }
    case SceneKind::kRough:
      return 0.08 * std::sin(0.5 * x) * std::sin(0.4 * y);
  }
  return 0.0;
}

double SceneSurface::gravel(double x, double y) const {
  if (options_.kind != SceneKind::kRough) return 0.0;
  double a = 0.0;
  for (const int i : bumps_near(x, y)) {
    const Bump& b = bumps_[static_cast<std::size_t>(i)];
    const double d = std::hypot(x - b.x, y - b.y);
    if (d < b.w) a = std::max(a, b.h);
  }
  return a;
}

Cloud generate_scene(const SceneOptions& o) {
  if (!(o.size_m > 0.0) || !std::isfinite(o.size_m))
    throw InputError("--size " + format_double(o.size_m) + ": expected a size > 0 [m]");
  if (!(o.density > 0.0) || !std::isfinite(o.density))
    throw InputError("--density " + format_double(o.density) + ": expected points per m^2 > 0");
  if (!(std::abs(o.tilt_rad) < 1.4))
    throw InputError("--tilt " + format_double(o.tilt_rad) + ": expected |tilt| < 1.4 rad");
  const double spacing = 1.0 / std::sqrt(o.density);
  const long long per_side = static_cast<long long>(std::ceil(o.size_m / spacing));
  if (per_side * per_side > 100000000LL)
    throw InputError("--size/--density: " + std::to_string(per_side * per_side) +
                     " points requested; expected at most 1e8 (a 500 m scene at 400 points/m^2)");
  const double cell = o.size_m / static_cast<double>(per_side);
  const double x0 = -0.5 * o.size_m;
  SceneSurface surface(o);
  Rng rng(o.seed);
  Cloud cloud;
  cloud.points.reserve(static_cast<size_t>(per_side * per_side));
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<Progress> bar;  // only once the work takes longer than a second
  for (long long i = 0; i < per_side; ++i) {
    if (!bar && std::chrono::steady_clock::now() - t0 > std::chrono::seconds(1)) {
      bar = std::make_unique<Progress>("scene", per_side);
      bar->advance(i);
    }
    if (bar) bar->advance();
    for (long long j = 0; j < per_side; ++j) {
      const double x = x0 + (static_cast<double>(i) + rng.uniform()) * cell;
      const double y = x0 + (static_cast<double>(j) + rng.uniform()) * cell;
      double z = surface.height(x, y);
      const double g = surface.gravel(x, y);
      if (g > 0.0) z += g * (2.0 * rng.uniform() - 1.0);
      cloud.points.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    }
  }
  if (bar) bar->finish();
  return cloud;
}

std::size_t write_scene_geotiff(const SceneOptions& options, const std::array<double, 3>& origin,
                                double rotate_rad, int epsg, const std::string& path) {
  if (!(options.size_m > 0.0) || !(options.density > 0.0))
    throw InputError("scene generate: expected a positive --size and --density");
  const double pixel = 1.0 / std::sqrt(options.density);
  const int n = std::max(1, static_cast<int>(std::lround(options.size_m / pixel)));
  if (static_cast<double>(n) * n > 1e9)
    throw InputError("scene generate: " + std::to_string(n) + " x " + std::to_string(n) +
                     " pixels; expected at most 1e9 (a lower --density or --size)");
  const SceneSurface surface(options);
  const double half = 0.5 * n * pixel, c = std::cos(rotate_rad), s = std::sin(rotate_rad);
  raster::Grid g;
  g.width = g.height = n;
  g.epsg = epsg;
  // Pixel corner (col, row) at scene (-half + col p, half - row p), rotated, then shifted.
  g.geotransform = {origin[0] - (c + s) * half, c * pixel, s * pixel,
                    origin[1] + (c - s) * half, s * pixel, -c * pixel};
  g.heights.resize(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      g.heights[static_cast<std::size_t>(j) * n + i] = static_cast<float>(
          origin[2] + surface.height(-half + (i + 0.5) * pixel, half - (j + 0.5) * pixel));
  raster::write_geotiff(g, path);
  return g.heights.size();
}

}  // namespace uneven::terrain
