#pragma once
/// Deterministic synthetic terrains for tests, examples and benchmarks (`uneven scene generate`).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {

enum class SceneKind { kHills, kCrater, kRamps, kRough, kPlane };

struct SceneOptions {
  SceneKind kind = SceneKind::kHills;
  std::uint64_t seed = 1;
  double size_m = 10.5;    ///< edge of the square, centred at the origin [m]
  double density = 400.0;  ///< points per square metre [1/m^2]
  double tilt_rad = 0.0;   ///< plane: slope angle about the y axis (z rises with x) [rad]
};

/// Parses "hills", "crater", ...; throws InputError listing the kinds.
SceneKind parse_scene_kind(const std::string& name);
const char* scene_kind_name(SceneKind kind);
std::vector<std::string> scene_kind_names();

/// The surface of a scene: height at (x, y) [m]. Noise-free (the `rough` kind adds per-point
/// gravel noise only when sampling). The same options always give the same surface.
/// A point sums only the features within their reach (Gaussian hills: 8 widths, where a hill is
/// below 1e-14 m), looked up in a grid, so sampling is linear in the number of points.
class SceneSurface {
 public:
  explicit SceneSurface(const SceneOptions& options);
  double height(double x, double y) const;
  /// Amplitude of per-point gravel noise at (x, y) [m] (non-zero only for `rough`).
  double gravel(double x, double y) const;

 private:
  struct Bump {
    double x, y, h, w;
  };
  /// Indices of the bumps that can reach the grid cell of (x, y), in increasing order (so sums
  /// run in the order of the bump list whatever the cell).
  const std::vector<int>& bumps_near(double x, double y) const;

  SceneOptions options_;
  std::vector<Bump> bumps_;
  double cell_ = 1.0;                   ///< lookup cell edge [m]
  double origin_ = 0.0;                 ///< lower corner of the lookup grid on both axes [m]
  int cells_ = 0;                       ///< lookup cells per axis
  std::vector<std::vector<int>> near_;  ///< per lookup cell
  std::vector<int> none_;
};

/// Samples the surface on a jittered grid of the requested density (a progress bar once it
/// takes longer than a second). Throws InputError on a non-positive size or density, or more
/// than 1e8 points.
Cloud generate_scene(const SceneOptions& options);

/// The scene's surface as a GeoTIFF elevation model: pixels of 1 / sqrt(density) m over the
/// square, heights at their centres, rotated by `rotate_rad` about the centre and shifted by
/// `origin` (the geotransform carries both), in the CRS `epsg` (0: none). Returns the pixel count.
std::size_t write_scene_geotiff(const SceneOptions& options, const std::array<double, 3>& origin,
                                double rotate_rad, int epsg, const std::string& path);

}  // namespace uneven::terrain
