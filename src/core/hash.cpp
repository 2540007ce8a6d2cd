#include "uneven/core/hash.hpp"

#include <xxhash.h>

#include <cstdio>

namespace uneven {

Hasher::Hasher() : state_(XXH3_createState()) {
  XXH3_64bits_reset(static_cast<XXH3_state_t*>(state_));
}
Hasher::~Hasher() { XXH3_freeState(static_cast<XXH3_state_t*>(state_)); }

void Hasher::update(const void* data, std::size_t size) {
  XXH3_64bits_update(static_cast<XXH3_state_t*>(state_), data, size);
}
void Hasher::update(const std::string& s) {
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  update(n);
  update(s.data(), s.size());
}
void Hasher::update(double v) { update(&v, sizeof v); }
void Hasher::update(std::int64_t v) { update(&v, sizeof v); }
std::uint64_t Hasher::digest() const {
  return XXH3_64bits_digest(static_cast<const XXH3_state_t*>(state_));
}

std::uint64_t hash_bytes(const void* data, std::size_t size) { return XXH3_64bits(data, size); }

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace uneven
