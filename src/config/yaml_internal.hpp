#pragma once
// Private to the config module: yaml-cpp does not leak into other modules' headers.
#include <yaml-cpp/yaml.h>

#include <string>

#include "uneven/config/config.hpp"

namespace uneven::config::detail {

/// "file:line:col" of a node (1-based), or just "file" when the node has no mark.
std::string where(const std::string& file, const YAML::Node& node);

/// Parses a whole file with yaml-cpp; InputError on a missing file or a syntax error.
YAML::Node load_yaml_file(const std::string& path);

/// Throws InputError when a mapping node has the same key twice (yaml-cpp accepts duplicates).
void reject_duplicate_keys(const YAML::Node& map, const std::string& file, const std::string& path);

/// True when `name` is a section of the configuration schema ("vehicle", "mapping", ...).
bool is_section(const std::string& name);

/// Applies a top-level key of a file: a value (`method`) or a section. False when `key` is
/// neither.
bool apply_top_level(Config& config, const std::string& key, const YAML::Node& node,
                     const std::string& file);

/// Applies one section mapping node (e.g. the value of `mapping:`) over the config.
void apply_section(Config& config, const std::string& section, const YAML::Node& node,
                   const std::string& file);

double as_double(const YAML::Node& node, const std::string& file, const std::string& key);
long long as_int(const YAML::Node& node, const std::string& file, const std::string& key);
std::string as_string(const YAML::Node& node, const std::string& file, const std::string& key);

}  // namespace uneven::config::detail
