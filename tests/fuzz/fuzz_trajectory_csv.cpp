// Fuzzes the trajectory CSV reader and what uneven track builds from it (finite differences and
// the tracking reference): parse or InputError; every derived value finite.
#include <cmath>
#include <string>

#include "uneven/core/error.hpp"
#include "uneven/core/kinematics.hpp"
#include "uneven/tracking/reference.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto poses = uneven::tracking::parse_trajectory_csv(text, "fuzz.csv");
    const auto kin = uneven::kinematics_from_poses(poses);
    const uneven::tracking::Reference ref(kin, 0.26, 0.5);
    for (double t : {0.0, 0.5 * ref.duration(), ref.duration() + 1.0}) {
      const auto r = ref.at(t);
      if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.yaw) ||
          !std::isfinite(r.v) || !std::isfinite(r.steer))
        __builtin_trap();
    }
  } catch (const uneven::InputError&) {
  }
  return 0;
}
