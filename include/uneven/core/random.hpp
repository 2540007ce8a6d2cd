#pragma once
/// A seeded, platform-independent random source (std distributions are implementation-defined,
/// so the conversions from raw bits are done here).
#include <cmath>
#include <cstdint>
#include <random>

namespace uneven {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n).
  std::uint64_t index(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * n) % n; }
  /// Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// A seed for the independent stream `salt` of `seed` (the splitmix64 finaliser: nearby seeds
/// and salts give unrelated streams). The front end's sampler and planner and the tracking noise
/// draw from streams of the pair's seed this way.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// The RNG seed of one pair of a run: the configured seed mixed with the pair id, so every pair
/// has its own stream whatever the order or thread it runs in (CONTRACT.md section 9).
inline std::uint64_t pair_stream_seed(std::uint64_t seed, int pair_id) {
  return seed * 1000003ULL + static_cast<std::uint64_t>(pair_id);
}

/// The seed of a synthetic scene's surface of kind `kind` (uneven scene generate). These three
/// mixes differ for history, not by design; unifying them would change every baseline, pair
/// draw and generated scene, so each is written here once and nowhere else.
inline std::uint64_t scene_surface_seed(std::uint64_t seed, std::uint64_t kind) {
  return seed * 0x9E3779B97F4A7C15ULL + kind;
}

}  // namespace uneven
