// Fuzzes the pairs CSV reader: parse or InputError, nothing else.
#include <string>

#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto pairs = uneven::config::parse_pairs_csv(text, "fuzz.csv");
    (void)pairs;
  } catch (const uneven::InputError&) {
  }
  return 0;
}
