// The strict loader of configuration files and --set assignments, and the printing of a
// configuration (to_yaml), over the schema of every key (schema.cpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "schema.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"
#include "yaml_internal.hpp"

namespace uneven::config {
namespace detail {

std::string where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

YAML::Node load_yaml_file(const std::string& path) {
  // A directory opens as a stream but fails on the first read, inside the parser (found by fuzzing:
  // an empty `config:` value resolves to the scenario's folder).
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": not a readable YAML file" +
                     (std::filesystem::is_directory(path, ec) ? std::string(" (it is a folder)")
                                                              : std::string()));
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open YAML file");
  try {
    YAML::Node root = YAML::Load(in);
    return root;
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
}

void reject_duplicate_keys(const YAML::Node& map, const std::string& file,
                           const std::string& path) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second)
      throw InputError(where(file, kv.first) + ": duplicate key '" +
                       (path.empty() ? "" : path + ".") + k + "'");
  }
}

static std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

double as_double(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) {
    if (auto v = parse_double(node.Scalar())) {
      if (std::isfinite(*v)) return *v;
    }
  }
  throw InputError(where(file, node) + ": " + key + ": expected a finite number, got " +
                   describe(node));
}

long long as_int(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) {
    if (auto v = parse_int(node.Scalar())) return *v;
  }
  throw InputError(where(file, node) + ": " + key + ": expected an integer, got " + describe(node));
}

std::string as_string(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) return node.Scalar();
  throw InputError(where(file, node) + ": " + key + ": expected a string, got " + describe(node));
}

}  // namespace detail

namespace {

using detail::Param;
using detail::schema;
using detail::where;

const Param* find_param(const std::string& key) {
  for (const auto& p : schema())
    if (p.key == key) return &p;
  return nullptr;
}

/// The names one level below `prefix` ("methods" -> "wang"; "mapping" -> "bounds, ..."), in
/// schema order, each once.
std::vector<std::string> children_of(const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& p : schema()) {
    if (p.key.size() <= prefix.size() + 1 || p.key.compare(0, prefix.size() + 1, prefix + ".") != 0)
      continue;
    const std::string rest = p.key.substr(prefix.size() + 1);
    const std::string name = rest.substr(0, rest.find('.'));
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

std::string known_keys_of(const std::string& section) {
  std::string s;
  for (const auto& name : children_of(section)) s += (s.empty() ? "" : ", ") + name;
  return s;
}

/// A top-level key that is a value, not a section (`method`).
bool is_top_level_value(const std::string& key) {
  const Param* p = nullptr;
  for (const auto& q : schema())
    if (q.key == key) p = &q;
  return p != nullptr && key.find('.') == std::string::npos;
}

}  // namespace

namespace detail {

bool is_section(const std::string& name) { return !children_of(name).empty(); }

bool apply_top_level(Config& config, const std::string& key, const YAML::Node& node,
                     const std::string& file) {
  if (is_top_level_value(key)) {
    find_param(key)->set(config, node, file);
    config.sources[key] = where(file, node);
    return true;
  }
  if (!is_section(key)) return false;
  apply_section(config, key, node, file);
  return true;
}

void apply_section(Config& config, const std::string& section, const YAML::Node& node,
                   const std::string& file) {
  if (!node.IsMap())
    throw InputError(where(file, node) + ": " + section + ": expected a mapping of keys");
  reject_duplicate_keys(node, file, section);
  for (const auto& kv : node) {
    const std::string key = section + "." + kv.first.Scalar();
    const Param* p = find_param(key);
    if (!p && is_section(key)) {  // a nested section (methods.wang)
      apply_section(config, key, kv.second, file);
      continue;
    }
    if (!p)
      throw InputError(where(file, kv.first) + ": unknown key '" + key + "' (known keys in " +
                       section + ": " + known_keys_of(section) + ")");
    p->set(config, kv.second, file);
    config.sources[key] = where(file, kv.second);
  }
}

}  // namespace detail

void apply_file(Config& config, const std::string& path) {
  const YAML::Node root = detail::load_yaml_file(path);
  if (root.IsNull()) return;  // an empty file overrides nothing
  if (!root.IsMap()) throw InputError(where(path, root) + ": expected a mapping of sections");
  detail::reject_duplicate_keys(root, path, "");
  for (const auto& kv : root) {
    const std::string section = kv.first.Scalar();
    if (!detail::apply_top_level(config, section, kv.second, path))
      throw InputError(where(path, kv.first) + ": unknown section '" + section +
                       "' (expected method, methods, vehicle, limits, mapping, frontend, "
                       "backend, tracking or bench)");
  }
}

void apply_set(Config& config, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment +
                     "': expected KEY=VALUE, e.g. mapping.xy_resolution=0.1");
  const std::string key = trim(assignment.substr(0, eq));
  const std::string value = assignment.substr(eq + 1);
  const Param* p = find_param(key);
  if (!p) {
    // The deepest known section the key lies in names the keys it has.
    std::string hint, prefix = key;
    while (prefix.find('.') != std::string::npos) {
      prefix = prefix.substr(0, prefix.rfind('.'));
      if (detail::is_section(prefix)) {
        hint = " (known keys in " + prefix + ": " + known_keys_of(prefix) + ")";
        break;
      }
    }
    throw InputError("--set " + key + ": unknown key" + hint);
  }
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::ParserException& e) {
    throw InputError("--set " + key + ": value '" + value + "' is not valid YAML: " + e.msg);
  }
  p->set(config, node, "--set");
  config.sources[key] = "--set";
}

std::string to_yaml(const Config& config) {
  std::ostringstream out;
  std::vector<std::string> open;  // the sections of the previous key, outermost first
  for (const auto& p : schema()) {
    std::vector<std::string> parts = split(p.key, '.');
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t same = 0;
    while (same < open.size() && same < parts.size() && open[same] == parts[same]) ++same;
    for (std::size_t i = same; i < parts.size(); ++i)
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
    open = parts;
    out << std::string(2 * parts.size(), ' ') << leaf << ": " << p.get(config) << "\n";
  }
  return out.str();
}

std::optional<ValueRange> parameter_range(const std::string& key) {
  const Param* p = find_param(key);
  if (!p) throw InputError("unknown configuration key '" + key + "'");
  return p->range;
}

void check_ranges(const Config& config) {
  for (const auto& p : schema()) {
    if (!p.outside) continue;
    const std::string value = p.outside(config);
    if (value.empty()) continue;
    const auto it = config.sources.find(p.key);
    const std::string source = it == config.sources.end() ? "default" : it->second;
    // A list element reads "key[i] = v", a scalar "key = v".
    throw InputError(source + ": " + p.key + (value[0] == '[' ? "" : " = ") + value +
                     ": expected " + p.range->expected);
  }
}

std::vector<std::string> parameter_keys() {
  std::vector<std::string> keys;
  for (const auto& p : schema()) keys.push_back(p.key);
  return keys;
}

std::string value_text(const Config& config, const std::string& key) {
  const Param* p = find_param(key);
  if (!p) throw InputError("unknown configuration key '" + key + "'");
  return p->get(config);
}

}  // namespace uneven::config
