#pragma once
// Shared by the libFuzzer harnesses: inputs that the readers take from files go through one
// scratch file per process.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace uneven::fuzz {

inline const std::string& scratch_path(const char* suffix) {
  static const std::string path = "/tmp/uneven-fuzz-" + std::to_string(getpid()) + suffix;
  return path;
}

inline void write_scratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
}

}  // namespace uneven::fuzz
