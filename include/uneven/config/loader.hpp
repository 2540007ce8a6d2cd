#pragma once
/// Strict loading of configuration files and `--set` overrides.
///
/// Every leaf of a file is a `section.key` of configs/default.yaml; an unknown key, a duplicate
/// key, a wrong type or an out-of-range value throws InputError with "file:line:col: key: expected
/// ...".
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"

namespace uneven::config {

/// Applies the sections of a configuration file over `config` (keys absent from the file keep
/// their value). Throws InputError on a missing file, bad YAML, unknown key or wrong type.
void apply_file(Config& config, const std::string& path);

/// Applies one `KEY=VALUE` override (VALUE is read as YAML, so `[1, 2]` is a list).
void apply_set(Config& config, const std::string& assignment);

/// The fully resolved configuration as YAML, one line per key, in schema order.
std::string to_yaml(const Config& config);

/// The values a numeric key accepts, as its schema row declares them (CONTRACT.md section 3):
/// every value, or every element of a list key, must lie in it.
struct ValueRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string expected;  ///< what the error says the key expects ("a value > 0")
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

/// The range of a key, or nothing for a key that has none (words, strings, flags, seeds, and
/// bounds and boxes, whose checks relate several values: validate makes those).
std::optional<ValueRange> parameter_range(const std::string& key);

/// Throws InputError "SOURCE: key = value: expected ..." for the first key, in schema order,
/// whose value lies outside its range (SOURCE is where the value was set, or "default").
void check_ranges(const Config& config);

/// Every parameter key, in schema order (e.g. "mapping.xy_resolution").
std::vector<std::string> parameter_keys();

/// The value of one key as YAML flow text ("0.05", "[-5, 5, -5, 5]", "periodic").
std::string value_text(const Config& config, const std::string& key);

}  // namespace uneven::config
