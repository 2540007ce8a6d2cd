#include "uneven/bench/folder.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"

namespace uneven::bench {

FolderState folder_state(const std::string& dir) {
  const std::string path = dir + "/meta.yaml";
  if (!std::filesystem::exists(path))
    throw InputError(path +
                     ": no meta.yaml (expected a results folder written by uneven bench "
                     "or uneven merge)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": cannot read (" + e.what() + ")");
  }
  auto text = [&](const char* key) {
    const YAML::Node n = root[key];
    return n && n.IsScalar() ? n.Scalar() : std::string();
  };
  FolderState s;
  s.merged = static_cast<bool>(root["merged_from"]);
  if (s.merged) {
    s.finished = true;
    s.complete = text("complete") != "false";
    s.why = s.complete ? "" : "merged from a partial set (" + text("missing") + ")";
    return s;
  }
  s.finished = !text("end_time").empty();
  s.interrupted = text("interrupted") == "true";
  const auto parts = split(text("shard"), '/');
  if (parts.size() == 2) {
    s.shard_index = static_cast<int>(parse_int(parts[0]).value_or(1));
    s.shard_count = static_cast<int>(parse_int(parts[1]).value_or(1));
  }
  if (!s.finished)
    s.why = "the run did not finish (killed, or still running): resume it with --resume";
  else if (s.interrupted)
    s.why = "the run was interrupted: resume it with --resume";
  else if (s.shard_count > 1)
    s.why = "it holds shard " + std::to_string(s.shard_index) + "/" +
            std::to_string(s.shard_count) + " only: merge every shard with uneven merge";
  s.complete = s.why.empty();
  return s;
}

}  // namespace uneven::bench
