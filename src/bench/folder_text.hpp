#pragma once
// Private to the bench module: the texts a results folder holds (meta.yaml, variants.yaml,
// pairs.csv) as they are written and read back, and what meta.yaml records of the machine.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "uneven/config/scenario.hpp"
#include "uneven/core/types.hpp"

namespace uneven::bench {

/// "[a, b, c]" with enough digits for UTM coordinates.
template <std::size_t N>
std::string list_text(const std::array<double, N>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

/// A YAML double-quoted scalar: quotes, backslashes and control characters escaped, so a
/// folder or scenario name cannot break meta.yaml.
std::string yaml_quote(const std::string& s);
/// A word for a POSIX shell: single-quoted, so the printed resume hint works verbatim.
std::string shell_quote(const std::string& s);
std::string variants_yaml(const std::vector<config::Variant>& variants);
std::string pairs_text(const std::vector<PosePair>& pairs);
/// First differing line of two texts, for the --resume and merge refusals.
std::string first_difference(const std::string& a, const std::string& b);
/// A YAML file this tool wrote into a results folder; a damaged one is an input error naming it.
YAML::Node load_folder_yaml(const std::string& path);
/// The variant names of a folder's variants.yaml, in run order.
std::vector<std::string> variant_names(const std::string& variants_path);
/// The file name of a pair's trajectory and tracking log in a results folder.
std::string trajectory_name(std::size_t variant, int pair);
std::string host_name();
/// The CPU model from /proc/cpuinfo ("unknown" elsewhere).
std::string cpu_model();

}  // namespace uneven::bench
