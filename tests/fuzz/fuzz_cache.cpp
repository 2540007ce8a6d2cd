// Fuzzes the mapping-cache reader against the identity of a fixed tiny map: any file must be
// read as valid or reported with a status, never crash; a "valid" cache must hold finite
// values. UNEVEN_FUZZ_WRITE_SEED=FILE writes a valid cache of that map (the seed corpus).
#include <cmath>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "uneven/config/config.hpp"
#include "uneven/mapping/builder.hpp"
#include "uneven/mapping/cache.hpp"

namespace {

struct Tiny {
  std::vector<uneven::Point3> points;
  uneven::config::Config config;
  uneven::mapping::CacheIdentity identity;
};

const Tiny& tiny() {
  static const Tiny t = [] {
    Tiny x;
    for (int i = -12; i <= 12; ++i)
      for (int j = -12; j <= 12; ++j) {
        const float px = 0.02f * i, py = 0.02f * j;
        x.points.push_back({px, py, 0.1f * px + 0.05f * py * py});
      }
    x.config.mapping.bounds = {-0.1, 0.1, -0.1, 0.1};
    x.config.mapping.yaw_cells = 4;
    x.config.mapping.ellipsoid = {0.06, 0.04, 0.04};
    x.config.mapping.forward_offset_m = 0.0;
    x.identity = uneven::mapping::make_identity(x.points, x.config.mapping,
                                                uneven::mapping::frame_of(x.config.mapping));
    return x;
  }();
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("UNEVEN_FUZZ_WRITE_SEED")) {
    const auto map =
        uneven::mapping::build_pose_map(tiny().points, tiny().config.mapping, 1, false);
    uneven::mapping::write_cache(out, map, tiny().identity);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = uneven::fuzz::scratch_path(".map");
  uneven::fuzz::write_scratch(path, data, size);
  const auto r = uneven::mapping::read_cache(path, tiny().identity);
  if (r.status == uneven::mapping::CacheStatus::kValid) {
    for (const auto& c : r.map.cells())
      if (!std::isfinite(c.z) || !std::isfinite(c.sigma)) __builtin_trap();
  }
  return 0;
}
