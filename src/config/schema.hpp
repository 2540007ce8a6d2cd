#pragma once
// Private to the config module: the schema of every configuration key (schema.cpp), read by the
// loader (yaml_loader.cpp).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uneven/config/loader.hpp"
#include "yaml_internal.hpp"

namespace uneven::config::detail {

/// One configuration key: how to read it from YAML, how to print it, and the values it accepts.
struct Param {
  std::string key;  // "section.name"
  std::function<void(Config&, const YAML::Node&, const std::string& file)> set;
  std::function<std::string(const Config&)> get;
  std::optional<ValueRange> range;  // numeric keys: every value (list element) must lie in it
  // The first value outside `range`, as the error shows it ("0", "[1] = 0"); empty when all lie in.
  std::function<std::string(const Config&)> outside;
};

/// Every key, in the order of configs/default.yaml (each section's keys contiguous).
const std::vector<Param>& schema();

}  // namespace uneven::config::detail
