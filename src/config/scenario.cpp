#include "uneven/config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "uneven/config/loader.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "yaml_internal.hpp"

namespace fs = std::filesystem;

namespace uneven::config {

using detail::as_double;
using detail::as_int;
using detail::as_string;
using detail::where;

bool is_yaml_path(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

Config load_config(const std::string& explicit_config, const std::vector<std::string>& sets) {
  Config c;
  if (!explicit_config.empty()) apply_file(c, explicit_config);
  for (const auto& s : sets) apply_set(c, s);
  validate(c);
  return c;
}

namespace {

/// A path named in a scenario, against the scenario's folder, made absolute so that every message
/// about it names the file that was looked for.
std::string resolve(const fs::path& dir, const std::string& p) {
  fs::path q(p);
  if (q.is_relative()) q = dir / q;
  std::error_code ec;
  const fs::path a = fs::absolute(q, ec);
  return (ec ? q : a).lexically_normal().string();
}

Pose2 read_pose(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsSequence() || n.size() != 3)
    throw InputError(where(file, n) + ": " + key + ": expected [x, y, yaw]");
  const Pose2 p{as_double(n[0], file, key + ".x"), as_double(n[1], file, key + ".y"),
                as_double(n[2], file, key + ".yaw")};
  if (const std::string hint = yaw_hint(p.yaw); !hint.empty())
    log::warn(where(file, n[2]) + ": " + key + ": " + hint);
  return p;
}

PairSource read_pairs(const YAML::Node& n, const std::string& file, const fs::path& dir) {
  PairSource ps;
  if (!n.IsMap() || n.size() != 1)
    throw InputError(where(file, n) +
                     ": pairs: expected exactly one of list, file or random (a mapping)");
  detail::reject_duplicate_keys(n, file, "pairs");
  const auto kv = *n.begin();
  const std::string kind = kv.first.Scalar();
  const YAML::Node& v = kv.second;
  if (kind == "list") {
    ps.kind = PairSource::Kind::kList;
    if (!v.IsSequence() || v.size() == 0)
      throw InputError(where(file, v) + ": pairs.list: expected a non-empty list of {start, goal}");
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string key = "pairs.list[" + std::to_string(i) + "]";
      const YAML::Node& e = v[i];
      if (!e.IsMap()) throw InputError(where(file, e) + ": " + key + ": expected {start, goal}");
      detail::reject_duplicate_keys(e, file, key);
      for (const auto& f : e) {
        const std::string k = f.first.Scalar();
        if (k != "start" && k != "goal")
          throw InputError(where(file, f.first) + ": unknown key '" + key + "." + k +
                           "' (expected start, goal)");
      }
      if (!e["start"] || !e["goal"])
        throw InputError(where(file, e) + ": " + key + ": needs both start and goal");
      PosePair p;
      p.id = static_cast<int>(i);
      p.start = read_pose(e["start"], file, key + ".start");
      p.goal = read_pose(e["goal"], file, key + ".goal");
      ps.list.push_back(p);
    }
  } else if (kind == "file") {
    ps.kind = PairSource::Kind::kFile;
    ps.file = resolve(dir, expand_env(as_string(v, file, "pairs.file"), where(file, v)));
    ps.list = read_pairs_csv(ps.file);
  } else if (kind == "random") {
    ps.kind = PairSource::Kind::kRandom;
    if (!v.IsMap())
      throw InputError(where(file, v) + ": pairs.random: expected {count, seed, min_distance_m}");
    detail::reject_duplicate_keys(v, file, "pairs.random");
    bool have_count = false;
    for (const auto& f : v) {
      const std::string k = f.first.Scalar();
      const std::string key = "pairs.random." + k;
      if (k == "count") {
        const long long c = as_int(f.second, file, key);
        if (c < 1 || c > 1000000)
          throw InputError(where(file, f.second) + ": " + key +
                           ": expected an integer in [1, 1000000]");
        ps.count = static_cast<int>(c);
        have_count = true;
      } else if (k == "seed") {
        const long long s = as_int(f.second, file, key);
        if (s < 0)
          throw InputError(where(file, f.second) + ": " + key + ": expected an integer >= 0");
        ps.seed = static_cast<std::uint64_t>(s);
      } else if (k == "min_distance_m") {
        ps.min_distance_m = as_double(f.second, file, key);
        if (ps.min_distance_m < 0.0)
          throw InputError(where(file, f.second) + ": " + key + ": expected a value >= 0");
      } else {
        throw InputError(where(file, f.first) + ": unknown key '" + key +
                         "' (expected count, seed, min_distance_m)");
      }
    }
    if (!have_count) throw InputError(where(file, v) + ": pairs.random: missing key 'count'");
  } else {
    throw InputError(where(file, kv.first) + ": unknown key 'pairs." + kind +
                     "' (expected list, file or random)");
  }
  return ps;
}

}  // namespace

namespace {

std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

using Sets = std::vector<std::pair<std::string, std::string>>;

Sets read_set_map(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsMap())
    throw InputError(where(file, n) + ": " + what + ": expected a mapping of KEY: VALUE");
  detail::reject_duplicate_keys(n, file, what);
  Sets out;
  for (const auto& kv : n) out.emplace_back(kv.first.Scalar(), flow_text(kv.second));
  return out;
}

Config apply_variant(const Config& base, const Sets& sets, const YAML::Node& node,
                     const std::string& file, const std::string& name) {
  Config c = base;
  try {
    for (const auto& [key, value] : sets) apply_set(c, key + "=" + value);
    validate(c);
  } catch (const InputError& e) {
    throw InputError(where(file, node) + ": variant '" + name + "': " + e.what());
  }
  for (const auto& [key, value] : sets)
    c.sources[key] = where(file, node) + " (variant " + name + ")";
  return c;
}

}  // namespace

/// Listed pairs (list or file) must differ: an input error, not a row. Whether they lie on the
/// map is checked once the map area is known (pipeline::scenario_pairs).
static void check_listed_pairs(const Scenario& sc) {
  const std::string source = sc.pairs.kind == PairSource::Kind::kFile ? sc.pairs.file : sc.path;
  for (const PosePair& p : sc.pairs.list) {
    if (std::hypot(p.goal.x - p.start.x, p.goal.y - p.start.y) < 1e-9 &&
        std::abs(wrap_angle(p.goal.yaw - p.start.yaw)) < 1e-9)
      throw InputError(source + ": pair " + std::to_string(p.id) + ": start equals goal");
  }
}

static void read_variants(const YAML::Node& root, const std::string& path, Scenario& sc) {
  std::vector<std::pair<std::string, Sets>> listed;
  std::vector<std::string> baselines;  // per listed variant
  YAML::Node listed_node, grid_node;
  bool has_listed = false, has_grid = false;
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (k == "variants") {
      listed_node = kv.second;
      has_listed = true;
    }
    if (k == "grid") {
      grid_node = kv.second;
      has_grid = true;
    }
  }
  if (has_listed) {
    if (!listed_node.IsSequence() || listed_node.size() == 0)
      throw InputError(where(path, listed_node) +
                       ": variants: expected a non-empty list of {name, set}");
    for (const auto& v : listed_node) {
      if (!v.IsMap())
        throw InputError(where(path, v) + ": variants: each entry is a mapping {name, set}");
      std::string name, baseline;
      Sets sets;
      for (const auto& kv : v) {
        const std::string k = kv.first.Scalar();
        if (k == "name")
          name = as_string(kv.second, path, "variants.name");
        else if (k == "set")
          sets = read_set_map(kv.second, path, "variants.set");
        else if (k == "baseline")
          baseline = as_string(kv.second, path, "variants.baseline");
        else
          throw InputError(where(path, kv.first) + ": variants: unknown key '" + k +
                           "' (expected name, set, baseline)");
      }
      if (name.empty()) throw InputError(where(path, v) + ": variants: entry without a name");
      if (name.find_first_of(",\n\r\"") != std::string::npos)
        throw InputError(where(path, v) + ": variants: name '" + name +
                         "' holds a comma, quote or line break (runs.csv's fields cannot)");
      for (const auto& [n, s] : listed)
        if (n == name)
          throw InputError(where(path, v) + ": variants: duplicate name '" + name + "'");
      listed.emplace_back(name, sets);
      baselines.push_back(baseline);
    }
    for (std::size_t i = 0; i < listed.size(); ++i) {
      const std::string& b = baselines[i];
      if (b.empty()) continue;
      const bool known = std::any_of(listed.begin(), listed.end(),
                                     [&b](const auto& entry) { return entry.first == b; });
      if (!known || b == listed[i].first)
        throw InputError(where(path, listed_node[i]) + ": variants: '" + listed[i].first +
                         "' has baseline '" + b + "', expected the name of another variant");
    }
  }
  std::vector<std::pair<std::string, Sets>> grid{{"", {}}};
  if (has_grid) {
    if (!grid_node.IsMap() || grid_node.size() == 0)
      throw InputError(where(path, grid_node) + ": grid: expected a mapping {KEY: [values]}");
    detail::reject_duplicate_keys(grid_node, path, "grid");
    for (const auto& kv : grid_node) {
      const std::string key = kv.first.Scalar();
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        throw InputError(where(path, kv.second) + ": grid." + key +
                         ": expected a non-empty list of values");
      // Short names: the key's last part ("weight_time=100"), unless two grid keys share it.
      const std::string leaf = key.substr(key.rfind('.') + 1);
      int same_leaf = 0;
      for (const auto& other : grid_node)
        same_leaf += other.first.Scalar().substr(other.first.Scalar().rfind('.') + 1) == leaf;
      const std::string label = same_leaf > 1 ? key : leaf;
      std::vector<std::pair<std::string, Sets>> next;
      for (const auto& [name, sets] : grid)
        for (const auto& value : kv.second) {
          Sets s = sets;
          s.emplace_back(key, flow_text(value));
          // A list value's commas would not survive runs.csv's unquoted fields: "[0.2 0.15]".
          std::string shown = flow_text(value);
          for (std::size_t c = shown.find(", "); c != std::string::npos; c = shown.find(", "))
            shown.replace(c, 2, " ");
          std::replace(shown.begin(), shown.end(), ',', ' ');
          next.emplace_back(name + (name.empty() ? "" : " ") + label + "=" + shown, s);
        }
      grid = std::move(next);
    }
  }
  if (listed.empty()) {
    listed.emplace_back("", Sets{});
    baselines.emplace_back();
  }
  if (has_grid)
    for (const auto& b : baselines)
      if (!b.empty())
        throw InputError(where(path, grid_node) +
                         ": variants: baseline cannot be combined with grid (the grid's variants "
                         "are named by their values; compare against the first)");
  for (std::size_t li = 0; li < listed.size(); ++li)
    for (const auto& [gname, gsets] : grid) {
      const auto& [lname, lsets] = listed[li];
      Variant v;
      v.baseline = baselines[li];
      v.name = lname.empty() ? (gname.empty() ? "default" : gname)
                             : (gname.empty() ? lname : lname + " " + gname);
      v.sets = lsets;
      v.sets.insert(v.sets.end(), gsets.begin(), gsets.end());
      const YAML::Node& node = !gname.empty() ? grid_node : has_listed ? listed_node : root;
      v.config = apply_variant(sc.config, v.sets, node, path, v.name);
      sc.variants.push_back(std::move(v));
    }
}

Scenario load_scenario(const std::string& path, const std::string& explicit_config,
                       const std::vector<std::string>& sets) {
  const YAML::Node root = detail::load_yaml_file(path);
  if (!root.IsMap()) throw InputError(path + ": expected a scenario mapping (name, terrain, ...)");
  detail::reject_duplicate_keys(root, path, "");
  const fs::path dir = fs::path(path).parent_path();

  Scenario sc;
  sc.path = path;
  sc.name = fs::path(path).stem().string();
  std::string scenario_base;
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (k == "name") {
      sc.name = as_string(kv.second, path, "name");
    } else if (k == "terrain") {
      sc.terrain =
          resolve(dir, expand_env(as_string(kv.second, path, "terrain"), where(path, kv.second)));
    } else if (k == "config") {
      scenario_base = resolve(dir, as_string(kv.second, path, "config"));
    } else if (k == "pairs") {
      sc.pairs = read_pairs(kv.second, path, dir);
    } else if (k == "variants" || k == "grid") {
      // read after the configuration is resolved
    } else if (!detail::is_section(k) && k != "method") {
      throw InputError(where(path, kv.first) + ": unknown key '" + k +
                       "' (expected name, terrain, config, pairs, variants, grid, method, or a "
                       "section: methods, vehicle, limits, mapping, frontend, backend, tracking, "
                       "bench)");
    }
  }
  if (sc.terrain.empty()) throw InputError(path + ": missing key 'terrain' (the cloud file)");

  sc.base_config = !explicit_config.empty() ? explicit_config : scenario_base;
  if (!sc.base_config.empty()) apply_file(sc.config, sc.base_config);
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (detail::is_section(k) || k == "method")
      detail::apply_top_level(sc.config, k, kv.second, path);
  }
  for (const auto& s : sets) apply_set(sc.config, s);
  validate(sc.config);
  check_listed_pairs(sc);
  read_variants(root, path, sc);
  return sc;
}

}  // namespace uneven::config
