// uneven merge: shard folders of one run into one folder, with a recomputed summary.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "folder_text.hpp"
#include "report.hpp"
#include "uneven/bench/folder.hpp"
#include "uneven/bench/runner.hpp"
#include "uneven/core/clock.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/files.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/version.hpp"
#include "uneven/metrics/record.hpp"
#include "uneven/metrics/summary.hpp"

namespace uneven::bench {
namespace fs = std::filesystem;
using metrics::CsvTable;
using metrics::read_csv;

int run_merge(const std::vector<std::string>& dirs, const std::string& out, bool allow_partial) {
  if (dirs.empty()) throw InputError("uneven merge: give the shard folders to merge");
  if (out.empty()) throw InputError("uneven merge: --out DIR is required");
  std::string config_text, variants_text, pairs_csv_text;
  CsvTable merged;
  std::map<std::pair<std::string, std::string>, std::string> seen;  // (variant, pair) -> folder
  for (const auto& d : dirs) {
    for (const char* f : {"config.yaml", "variants.yaml", "pairs.csv", "runs.csv"})
      if (!fs::exists(d + "/" + f)) throw InputError(d + ": not a results folder (no " + f + ")");
    const std::string c = read_file(d + "/config.yaml"), v = read_file(d + "/variants.yaml"),
                      p = read_file(d + "/pairs.csv");
    if (config_text.empty()) {
      config_text = c;
      variants_text = v;
      pairs_csv_text = p;
    } else {
      if (c != config_text)
        throw InputError(d + "/config.yaml differs from " + dirs[0] + "'s (" +
                         first_difference(config_text, c) + ")");
      if (v != variants_text) throw InputError(d + "/variants.yaml differs from " + dirs[0] + "'s");
      if (p != pairs_csv_text) throw InputError(d + "/pairs.csv differs from " + dirs[0] + "'s");
    }
    bool partial = false;
    const CsvTable t = read_csv(d + "/runs.csv", &partial);
    if (partial) log::warn(d + "/runs.csv: its last row is incomplete and is left out");
    if (t.rows.empty()) continue;
    if (merged.header.empty()) merged.header = t.header;
    if (t.header != merged.header)
      throw InputError(d + "/runs.csv: columns differ from the other folders'");
    const int cv = t.column("variant"), cp = t.column("pair_id");
    for (const auto& r : t.rows) {
      const auto key =
          std::make_pair(r[static_cast<std::size_t>(cv)], r[static_cast<std::size_t>(cp)]);
      if (seen.count(key))
        throw InputError(d + "/runs.csv: pair " + key.second + " of variant '" + key.first +
                         "' is also in " + seen[key] + " (shards overlap)");
      seen[key] = d;
      merged.rows.push_back(r);
    }
  }
  // Every member finished, and together they hold every shard of one split (CONTRACT.md 12).
  std::vector<std::string> problems;
  std::set<int> shards;
  int shard_count = 0;
  for (const auto& d : dirs) {
    const FolderState st = folder_state(d);
    if (!st.finished || st.interrupted || (st.merged && !st.complete))
      problems.push_back(d + ": " + st.why);
    if (st.merged) continue;
    if (shard_count == 0) shard_count = st.shard_count;
    if (st.shard_count != shard_count)
      throw InputError(d + ": shard " + std::to_string(st.shard_index) + "/" +
                       std::to_string(st.shard_count) + " does not belong to a split into " +
                       std::to_string(shard_count) + " (as " + dirs[0] + ")");
    shards.insert(st.shard_index);
  }
  std::string missing;
  for (int k = 1; k <= shard_count; ++k)
    if (!shards.count(k))
      missing +=
          (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(shard_count);
  if (!missing.empty()) problems.push_back("shards missing: " + missing);
  std::string why;
  for (const auto& p : problems) why += (why.empty() ? "" : "; ") + p;
  if (!why.empty() && !allow_partial)
    throw RunError("uneven merge: the set is incomplete (" + why +
                   "); merge every shard of finished runs, or give --allow-partial to merge "
                   "them marked complete: false");
  if (merged.header.empty()) merged.header = metrics::record_columns();
  const std::vector<std::string> names = variant_names(dirs[0] + "/variants.yaml");
  const int cv = merged.column("variant"), cp = merged.column("pair_id");
  auto rank = [&](const std::string& v) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), v) - names.begin());
  };
  std::sort(merged.rows.begin(), merged.rows.end(), [&](const auto& a, const auto& b) {
    const auto ra = rank(a[static_cast<std::size_t>(cv)]),
               rb = rank(b[static_cast<std::size_t>(cv)]);
    if (ra != rb) return ra < rb;
    return parse_int(a[static_cast<std::size_t>(cp)]).value_or(0) <
           parse_int(b[static_cast<std::size_t>(cp)]).value_or(0);
  });
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw RunError(out + ": cannot create the folder: " + ec.message());
  if (fs::exists(out + "/runs.csv"))
    throw InputError(out + " already holds runs.csv; merge into a new folder");
  write_text_file(out + "/config.yaml", config_text);
  write_text_file(out + "/variants.yaml", variants_text);
  write_text_file(out + "/pairs.csv", pairs_csv_text);
  metrics::write_csv(out + "/runs.csv", merged);
  std::string meta = "merged_from:\n";
  for (const auto& d : dirs) meta += "  - " + yaml_quote(d) + "\n";
  const YAML::Node first_meta = load_folder_yaml(dirs[0] + "/meta.yaml");
  const std::string scenario = first_meta["scenario"] && first_meta["scenario"].IsScalar()
                                   ? first_meta["scenario"].Scalar()
                                   : std::string();
  meta += "scenario: " + yaml_quote(scenario) + "\nmerged_at: " + utc_now() +
          "\ngit_commit: " + yaml_quote(git_commit()) +
          "\ncomplete: " + (why.empty() ? "true" : "false") + "\n";
  if (!why.empty()) meta += "missing: " + yaml_quote(why) + "\n";
  write_text_file(out + "/meta.yaml", meta);
  Provenance prov;
  prov.title =
      (scenario.empty() ? fs::path(out).filename().string() : fs::path(scenario).stem().string()) +
      " (merged from " + std::to_string(dirs.size()) + " folders)";
  prov.writer = "uneven merge";
  prov.complete = why.empty();
  prov.why_incomplete = why;
  finish_folder(out, names, prov);
  if (!why.empty()) log::warn("merged a partial set, marked complete: false: " + why);
  std::printf("merged       %zu folders, %zu rows -> %s\n", dirs.size(), merged.rows.size(),
              out.c_str());
  return 0;
}

}  // namespace uneven::bench
