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

/// The RNG seed of one pair of a run: the configured seed mixed with the pair id, so every pair
/// has its own stream whatever the order or thread it runs in (CONTRACT.md section 9).
inline std::uint64_t pair_stream_seed(std::uint64_t seed, int pair_id) {
  return seed * 1000003ULL + static_cast<std::uint64_t>(pair_id);
}

}  // namespace uneven
