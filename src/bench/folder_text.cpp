#include "folder_text.hpp"

#include <unistd.h>

#include <fstream>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"

namespace uneven::bench {

/// A YAML double-quoted scalar: quotes, backslashes and control characters escaped, so a
/// folder or scenario name cannot break meta.yaml.
std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// A word for a POSIX shell: single-quoted, so the printed resume hint works verbatim.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string variants_yaml(const std::vector<config::Variant>& variants) {
  std::string s;
  for (const auto& v : variants) {
    s += "- name: " + yaml_quote(v.name) + "\n";
    if (!v.baseline.empty()) s += "  baseline: " + yaml_quote(v.baseline) + "\n";
    s += "  set: {";
    for (std::size_t i = 0; i < v.sets.size(); ++i)
      s += (i ? ", " : "") + v.sets[i].first + ": " + v.sets[i].second;
    s += "}\n";
  }
  return s;
}

std::string pairs_text(const std::vector<PosePair>& pairs) {
  std::string s = "pair_id,sx,sy,syaw,gx,gy,gyaw\n";
  char buf[256];
  for (const auto& p : pairs) {
    std::snprintf(buf, sizeof buf, "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", p.id, p.start.x, p.start.y,
                  p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw);
    s += buf;
  }
  return s;
}

/// First differing line of two texts, for the --resume refusal.
std::string first_difference(const std::string& a, const std::string& b) {
  const auto la = split(a, '\n'), lb = split(b, '\n');
  for (std::size_t i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const std::string x = i < la.size() ? la[i] : "(end)", y = i < lb.size() ? lb[i] : "(end)";
    if (x != y)
      return "line " + std::to_string(i + 1) + ": folder has '" + x + "', this run has '" + y + "'";
  }
  return "identical";
}

/// A YAML file this tool wrote into a results folder; a damaged one is an input error naming it.
YAML::Node load_folder_yaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": cannot read (" + e.what() + ")");
  }
}

/// The variant names of a folder's variants.yaml, in run order.
std::vector<std::string> variant_names(const std::string& variants_path) {
  std::vector<std::string> names;
  const YAML::Node root = load_folder_yaml(variants_path);
  if (!root.IsSequence()) throw InputError(variants_path + ": expected a list of {name, set}");
  for (const auto& v : root) {
    if (!v.IsMap() || !v["name"] || !v["name"].IsScalar())
      throw InputError(variants_path + ": every entry needs a name");
    names.push_back(v["name"].Scalar());
  }
  return names;
}

std::string trajectory_name(std::size_t variant, int pair) {
  return "v" + std::to_string(variant) + "-pair" + std::to_string(pair) + ".csv";
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return trim(line.substr(line.find(':') + 1));
  return "unknown";
}

}  // namespace uneven::bench
