#pragma once
/// Strict loading of configuration files and `--set` overrides.
///
/// Every leaf of a file is a `section.key` of configs/default.yaml; an unknown key, a duplicate
/// key, a wrong type or an out-of-range value throws InputError with "file:line:col: key: expected
/// ...".
#include <cstdint>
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

/// Every parameter key, in schema order (e.g. "mapping.xy_resolution").
std::vector<std::string> parameter_keys();

/// The value of one key as YAML flow text ("0.05", "[-5, 5, -5, 5]", "periodic").
std::string value_text(const Config& config, const std::string& key);

}  // namespace uneven::config
