// Fuzzes the scenario loader (and with it the configuration loader and the pairs reader): any
// input must load or be rejected with InputError, never crash or throw anything else.
#include "fuzz_support.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = uneven::fuzz::scratch_path(".yaml");
  uneven::fuzz::write_scratch(path, data, size);
  try {
    const auto sc = uneven::config::load_scenario(path, "", {});
    (void)sc;
  } catch (const uneven::InputError&) {
  }
  return 0;
}
