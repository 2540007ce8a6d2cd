#include <cmath>
#include <map>
#include <set>

#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"

namespace uneven::config {

std::vector<PosePair> parse_pairs_csv(const std::string& text, const std::string& name) {
  const std::vector<std::string> lines = split(text, '\n');
  size_t li = 0;
  while (li < lines.size() && trim(lines[li]).empty()) ++li;
  if (li == lines.size())
    throw InputError(name + ": empty pairs file (expected a header sx,sy,syaw,gx,gy,gyaw)");
  std::map<std::string, size_t> col;
  const auto header = split(trim(lines[li]), ',');
  for (size_t i = 0; i < header.size(); ++i) col[trim(header[i])] = i;
  static const char* const kRequired[] = {"sx", "sy", "syaw", "gx", "gy", "gyaw"};
  for (const char* c : kRequired)
    if (!col.count(c))
      throw InputError(name + ":" + std::to_string(li + 1) + ": missing column '" + c +
                       "' (expected header with sx,sy,syaw,gx,gy,gyaw)");
  const bool has_id = col.count("pair_id") > 0;
  std::vector<PosePair> pairs;
  std::set<int> ids;
  bool warned = false;
  for (size_t i = li + 1; i < lines.size(); ++i) {
    const std::string line = trim(lines[i]);
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != header.size())
      throw InputError(name + ":" + std::to_string(i + 1) + ": expected " +
                       std::to_string(header.size()) + " fields, got " +
                       std::to_string(cells.size()));
    auto num = [&](const char* c) {
      const auto v = parse_double(cells[col.at(c)]);
      if (!v || !std::isfinite(*v))
        throw InputError(name + ":" + std::to_string(i + 1) + ": column '" + c +
                         "': expected a finite number, got '" + trim(cells[col.at(c)]) + "'");
      return *v;
    };
    PosePair p;
    if (has_id) {
      const auto id = parse_int(cells[col.at("pair_id")]);
      if (!id || *id < 0 || *id > 100000000)
        throw InputError(name + ":" + std::to_string(i + 1) +
                         ": column 'pair_id': expected a non-negative integer, got '" +
                         trim(cells[col.at("pair_id")]) + "'");
      p.id = static_cast<int>(*id);
    } else {
      p.id = static_cast<int>(pairs.size());
    }
    if (!ids.insert(p.id).second)
      throw InputError(name + ":" + std::to_string(i + 1) + ": duplicate pair_id " +
                       std::to_string(p.id));
    p.start = {num("sx"), num("sy"), num("syaw")};
    p.goal = {num("gx"), num("gy"), num("gyaw")};
    for (const double yaw : {p.start.yaw, p.goal.yaw})
      if (const std::string hint = yaw_hint(yaw); !hint.empty() && !warned) {
        log::warn(name + ":" + std::to_string(i + 1) + ": " + hint);
        warned = true;  // once per file
      }
    pairs.push_back(p);
  }
  if (pairs.empty()) throw InputError(name + ": no pairs after the header");
  return pairs;
}

std::vector<PosePair> read_pairs_csv(const std::string& path) {
  return parse_pairs_csv(read_file(path), path);
}

}  // namespace uneven::config
