#pragma once
// The scenario the bench CLI tests share: a small generated terrain, two variants, random pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "test_support.hpp"
#include "uneven/core/text.hpp"

namespace uneven {

using test::read_text;
using test::run_uneven;
using test::TempDir;
using test::write_text;

/// A small generated terrain and a scenario with two variants on 6 random pairs.
class BenchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("XDG_CACHE_HOME", t_.file("cache").c_str(), 1);
    const auto r = run_uneven(
        "scene generate --kind hills --seed 2 --size 4.5 --density 400 --out " + t_.file("h.pcd"));
    ASSERT_EQ(r.status, 0) << r.err;
    write_scenario(6);
  }
  void write_scenario(int pairs) {
    write_text(scenario(),
               "name: small\nterrain: h.pcd\n"
               "mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
               // Iteration budgets decide; the clocks are safety nets that must not fire even
               // under sanitizers on a loaded machine (they would make rows differ between runs).
               "frontend: {max_iterations: 1500, time_limit_s: 600}\nbackend: {time_limit_s: 600}\n"
               "pairs:\n  random: {count: " +
                   std::to_string(pairs) +
                   ", seed: 3, min_distance_m: 1.5}\n"
                   "variants:\n  - {name: full, set: {backend.terrain_model: full}}\n"
                   "  - {name: flat, set: {backend.terrain_model: flat}}\n");
  }
  std::string scenario() const { return t_.file("s.yaml"); }
  std::string dir(const std::string& name) const { return t_.file(name); }
  test::RunResult bench(const std::string& out, const std::string& extra = "") const {
    return run_uneven("bench " + scenario() + " --quiet --out " + out + " " + extra);
  }
  TempDir t_;
};

/// runs.csv rows without the timing columns (*_ms*), sorted by variant and pair: the form in
/// which CONTRACT.md section 7 compares runs.
inline std::vector<std::string> comparable_rows(const std::string& runs_csv) {
  const auto lines = split(read_text(runs_csv), '\n');
  std::vector<std::string> out;
  if (lines.empty()) return out;
  const auto header = split(lines[0], ',');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto cells = split(lines[i], ',');
    std::string row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k)
      if (header[k].find("_ms") == std::string::npos) row += cells[k] + ",";
    out.push_back(row);
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

}  // namespace uneven
