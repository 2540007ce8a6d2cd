#pragma once
/// Content hashing (XXH3-64) for cache identities and checksums.
#include <cstddef>
#include <cstdint>
#include <string>

namespace uneven {

/// Incremental 64-bit hash. Not cryptographic: it detects accidental change, not tampering.
class Hasher {
 public:
  Hasher();
  ~Hasher();
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;

  void update(const void* data, std::size_t size);
  void update(const std::string& s);
  void update(double v);
  void update(std::int64_t v);
  std::uint64_t digest() const;

 private:
  void* state_;
};

/// One-shot hash of a byte range.
std::uint64_t hash_bytes(const void* data, std::size_t size);

/// 16 lowercase hex digits.
std::string hex64(std::uint64_t v);

}  // namespace uneven
