#include "uneven/mapping/pose_map.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "uneven/core/types.hpp"

namespace uneven::mapping {

GridSpec GridSpec::from_config(const config::MappingConfig& m) {
  assert(m.bounds && "GridSpec::from_config(m) needs explicit mapping.bounds");
  return from_config(m, *m.bounds);
}

GridSpec GridSpec::from_config(const config::MappingConfig& m, const std::array<double, 4>& b) {
  GridSpec g;
  g.x_min = b[0];
  g.y_min = b[2];
  g.xy_resolution = m.xy_resolution;
  g.nx = static_cast<int>(std::lround((b[1] - b[0]) / m.xy_resolution));
  g.ny = static_cast<int>(std::lround((b[3] - b[2]) / m.xy_resolution));
  g.nyaw = config::yaw_cell_count(m);
  g.yaw_min = config::yaw_origin(m);
  g.yaw_resolution = config::yaw_resolution(m);
  g.yaw_periodic = m.yaw_layout == config::YawLayout::kPeriodic;
  return g;
}

int GridSpec::yaw_cell(double yaw) const {
  const double w = wrap_angle(yaw);  // [-pi, pi)
  int k = static_cast<int>(std::floor((w - yaw_min) / yaw_resolution));
  if (yaw_periodic) {
    k %= nyaw;
    if (k < 0) k += nyaw;
  } else {
    // The authors' 64-cell layout spans 2 pi + 0.05: clamp instead of wrapping.
    k = std::clamp(k, 0, nyaw - 1);
  }
  return k;
}

namespace {

/// Zeroed memory in 2 MiB-aligned blocks with a transparent-huge-page hint: touching 44 MB of
/// 4 KiB pages one fault at a time costs about 0.1 s on the project's machines.
std::shared_ptr<void> allocate_zeroed(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  const std::size_t size = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, size);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  ::madvise(p, size, MADV_HUGEPAGE);
#endif
  std::memset(p, 0, size);
  return std::shared_ptr<void>(p, [](void* q) { std::free(q); });
}

}  // namespace

PoseMap::PoseMap(const GridSpec& spec) : spec_(spec), writable_(true) {
  const std::size_t n = count();
  // Cells first (16-byte aligned), flags after them.
  std::shared_ptr<void> block = allocate_zeroed(n * sizeof(CellValue) + n);
  auto* base = static_cast<unsigned char*>(block.get());
  cells_ = reinterpret_cast<const CellValue*>(base);
  flags_ = base + n * sizeof(CellValue);
  owner_ = std::move(block);
}

PoseMap PoseMap::view(const GridSpec& spec, std::shared_ptr<const void> owner,
                      const CellValue* cells, const std::uint8_t* flags) {
  PoseMap m;
  m.spec_ = spec;
  m.owner_ = std::move(owner);
  m.cells_ = cells;
  m.flags_ = flags;
  m.writable_ = false;
  return m;
}

Span<CellValue> PoseMap::cells() {
  assert(writable_ && "a memory-mapped pose map is read-only");
  return {const_cast<CellValue*>(cells_), count()};
}

Span<std::uint8_t> PoseMap::flags() {
  assert(writable_ && "a memory-mapped pose map is read-only");
  return {const_cast<std::uint8_t*>(flags_), count()};
}

}  // namespace uneven::mapping
