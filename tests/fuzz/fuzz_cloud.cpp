// Fuzzes the terrain readers (PCD and PLY headers, the counted-from-data leniency of issue 35,
// text point lists, LAS 1.2-1.4 of issue 34): any file must load or be refused with an InputError,
// never crash or hang; a loaded cloud holds finite points only. The first byte picks the reader
// (the extension).
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/terrain/cloud.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  uneven::log::set_level(uneven::log::Level::kOff);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::string kBase = uneven::fuzz::scratch_path("");
  static const std::string kPaths[] = {kBase + ".pcd", kBase + ".ply", kBase + ".xyz",
                                       kBase + ".las"};
  const std::string& path = kPaths[data[0] % 4];
  uneven::fuzz::write_scratch(path, data + 1, size - 1);
  // Every other LAS input filters ground only, so the class path is fuzzed too.
  uneven::terrain::LoadOptions options;
  if (data[0] % 8 == 7) options.las_classes = {2};
  try {
    const uneven::terrain::WorldCloud c = uneven::terrain::load_cloud(path, nullptr, options);
    for (const auto& p : c.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  } catch (const uneven::InputError&) {
  }
  return 0;
}
