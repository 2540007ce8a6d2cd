#pragma once
/// Scenario files: a terrain, a configuration and the start-goal pairs to plan.
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"

namespace uneven::config {

/// How a scenario names its start-goal pairs.
struct PairSource {
  enum class Kind { kNone, kList, kFile, kRandom };
  Kind kind = Kind::kNone;
  std::vector<PosePair> list;   ///< kList, and kFile once read
  std::string file;             ///< kFile: resolved path of the CSV
  int count = 0;                ///< kRandom: number of pairs
  std::uint64_t seed = 1;       ///< kRandom: RNG seed
  double min_distance_m = 3.0;  ///< kRandom: minimum start-goal distance [m]
};

/// One configuration of a sweep: a name and the keys it sets over the scenario's configuration.
struct Variant {
  std::string name;
  /// The variant summary.csv compares this one with pair by pair (`baseline:` in the scenario);
  /// empty: the first variant.
  std::string baseline;
  std::vector<std::pair<std::string, std::string>> sets;  ///< key, YAML value text
  Config config;  ///< the scenario's configuration with `sets` applied, validated
};

struct Scenario {
  std::string path;         ///< the scenario file as given
  std::string name;         ///< `name:`, default the file stem
  std::string terrain;      ///< resolved terrain cloud path
  std::string base_config;  ///< the configuration file applied under the scenario's overrides
  Config config;            ///< fully resolved and validated
  PairSource pairs;
  /// `variants:` (a list of {name, set: {KEY: VALUE}}) and/or `grid:` ({KEY: [v1, v2, ...]}, the
  /// cartesian product, combined with each listed variant). Without either: one variant
  /// "default" with the scenario's configuration. A variant's keys win over --set.
  std::vector<Variant> variants;
};

/// Loads the base configuration for a command: `explicit_config` when given, otherwise the
/// built-in defaults. Then applies `sets` and validates.
Config load_config(const std::string& explicit_config, const std::vector<std::string>& sets);

/// Loads and validates a scenario. Resolution order: base configuration (`explicit_config` if
/// given, else the scenario's `config:`, else the built-in defaults), then the scenario's own
/// sections, then `sets`. Relative paths resolve against the scenario's folder.
/// Throws InputError naming the file, line and key on any problem.
Scenario load_scenario(const std::string& path, const std::string& explicit_config,
                       const std::vector<std::string>& sets);

/// True when the path names a scenario/config file (.yaml or .yml) rather than a cloud.
bool is_yaml_path(const std::string& path);

/// Reads a pairs CSV with header columns sx,sy,syaw,gx,gy,gyaw (optional pair_id; any order).
/// Throws InputError naming the file, line and column on a missing column or a bad value.
std::vector<PosePair> read_pairs_csv(const std::string& path);
/// Parses pairs CSV text; `name` is used in error messages.
std::vector<PosePair> parse_pairs_csv(const std::string& text, const std::string& name);

}  // namespace uneven::config
