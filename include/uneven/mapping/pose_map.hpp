#pragma once
/// The terrain pose mapping stored on an (x, y, yaw) grid (DESIGN.md section 2).
///
/// Each cell holds the plane fit of the terrain under a robot at the cell centre: height z [m],
/// surface variation sigma (on the mapping.sigma_scale scale) and the first two components (a, b)
/// of the unit body normal z_b (the third, c = sqrt(1 - a^2 - b^2), is positive).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "uneven/config/config.hpp"

namespace uneven::mapping {

/// Grid geometry. Cell centres are at origin + (i + 0.5) * resolution on each axis.
struct GridSpec {
  double x_min = 0.0, y_min = 0.0;  ///< lower corner [m]
  double xy_resolution = 0.05;      ///< [m]
  int nx = 0, ny = 0;               ///< cells along x and y
  int nyaw = 0;                     ///< yaw cells
  double yaw_min = 0.0;             ///< lower edge of yaw cell 0 [rad]
  double yaw_resolution = 0.1;      ///< [rad]
  bool yaw_periodic = true;         ///< true: the yaw cells form a ring of exactly 2 pi

  double x_max() const { return x_min + nx * xy_resolution; }
  double y_max() const { return y_min + ny * xy_resolution; }
  double x_center(int ix) const { return x_min + (ix + 0.5) * xy_resolution; }
  double y_center(int iy) const { return y_min + (iy + 0.5) * xy_resolution; }
  double yaw_center(int k) const { return yaw_min + (k + 0.5) * yaw_resolution; }
  std::int64_t cell_count() const { return static_cast<std::int64_t>(nx) * ny * nyaw; }
  std::int64_t index(int ix, int iy, int k) const {
    return (static_cast<std::int64_t>(ix) * ny + iy) * nyaw + k;
  }
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max() && y >= y_min && y <= y_max();
  }
  /// The yaw cell containing `yaw` (any real angle).
  int yaw_cell(double yaw) const;

  /// The grid of `m` over `local_bounds` ([x_min, x_max, y_min, y_max] in the local frame [m]).
  static GridSpec from_config(const config::MappingConfig& m,
                              const std::array<double, 4>& local_bounds);
  /// The grid of `m` over its explicit mapping.bounds taken as local (origin 0); asserts that
  /// the bounds are given (tests and tools that build maps without a cloud frame).
  static GridSpec from_config(const config::MappingConfig& m);
};

/// Values of one cell. 16 bytes: the whole grid of 200 x 200 x 64 cells is 41 MB.
struct CellValue {
  float z = 0.0f;      ///< [m]
  float sigma = 0.0f;  ///< surface variation [-]
  float a = 0.0f;      ///< z_b.x [-]
  float b = 0.0f;      ///< z_b.y [-]
};

/// Why a cell has no plane fit.
enum CellFlag : std::uint8_t {
  kFitted = 0,
  kUnknown = 1,  ///< fewer than mapping.min_points points (or a rank-deficient fit)
};

/// A contiguous view of cells or flags.
template <typename T>
class Span {
 public:
  Span() = default;
  Span(T* data, std::size_t size) : data_(data), size_(size) {}
  T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() const { return data_; }
  T* end() const { return data_ + size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// The grid's cells and flags. Either owns writable memory (construction) or views a read-only
/// memory-mapped cache file (loading: no copy, no per-page zeroing). Cheap to move.
class PoseMap {
 public:
  PoseMap() = default;
  /// Allocates a zeroed, writable grid (huge-page backed where the kernel allows).
  explicit PoseMap(const GridSpec& spec);
  /// A read-only view of memory kept alive by `owner` (e.g. a file mapping).
  static PoseMap view(const GridSpec& spec, std::shared_ptr<const void> owner,
                      const CellValue* cells, const std::uint8_t* flags);

  const GridSpec& spec() const { return spec_; }
  /// Writable access; only for a map this object allocated (asserted).
  Span<CellValue> cells();
  Span<std::uint8_t> flags();
  Span<const CellValue> cells() const { return {cells_, count()}; }
  Span<const std::uint8_t> flags() const { return {flags_, count()}; }

  const CellValue& at(int ix, int iy, int k) const { return cells_[spec_.index(ix, iy, k)]; }
  std::uint8_t flag(int ix, int iy, int k) const { return flags_[spec_.index(ix, iy, k)]; }

  /// Bytes held by the grid data.
  std::size_t memory_bytes() const { return count() * (sizeof(CellValue) + 1); }

 private:
  std::size_t count() const { return static_cast<std::size_t>(spec_.cell_count()); }

  GridSpec spec_;
  std::shared_ptr<const void> owner_;
  const CellValue* cells_ = nullptr;
  const std::uint8_t* flags_ = nullptr;
  bool writable_ = false;
};

}  // namespace uneven::mapping
