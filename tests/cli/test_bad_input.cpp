// The bad-input corpus (tests/corpus/bad_input/cases.tsv): every case gets its exact message and
// exit status. Plus the cache cases (truncated, other version, other parameters, flipped bytes)
// and the faults of issue 9: concurrent cache builds, a full disk, a runaway optimisation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "test_support.hpp"
#include "uneven/core/text.hpp"

namespace uneven {
namespace {

using test::read_text;
using test::run_uneven;
using test::TempDir;

std::string corpus_dir() { return test::source_dir() + "/tests/corpus/bad_input"; }

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}

TEST(BadInput, EveryCorpusCaseGivesItsMessageAndExitStatus) {
  const auto lines = split(read_text(corpus_dir() + "/cases.tsv"), '\n');
  int cases = 0;
  for (const auto& line : lines) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line, '\t');
    ASSERT_EQ(f.size(), 4u) << "malformed case line: " << line;
    TempDir t;
    setenv("XDG_CACHE_HOME", t.file("cache").c_str(), 1);
    const std::string args = replace_all(replace_all(f[1], "{c}", corpus_dir()), "{t}", t.path());
    const auto r = run_uneven(args);
    EXPECT_EQ(r.status, std::stoi(f[2])) << f[0] << ": " << args << "\n" << r.err;
    EXPECT_NE((r.err + r.out).find(f[3]), std::string::npos)
        << f[0] << ": expected '" << f[3] << "'\n"
        << r.err;
    // Input errors are one clear line, never a crash or a stack trace.
    if (r.status == 2) {
      EXPECT_NE(r.err.find("[error] "), std::string::npos) << f[0];
    }
    ++cases;
  }
  EXPECT_GE(cases, 30);
}

/// A small valid cache, then damaged copies: each is refused with --no-rebuild (exit 2, naming
/// what is wrong) and rebuilt with a warning without it (exit 0).
TEST(BadInput, DamagedCachesAreNamedAndRebuilt) {
  TempDir t;
  const std::string terrain = corpus_dir() + "/small_hills.pcd";
  const std::string grid = " --set 'mapping.bounds=[-1, 1, -1, 1]' --set mapping.yaw_cells=8";
  const std::string good = t.file("good.map");
  ASSERT_EQ(run_uneven("map --quiet --terrain " + terrain + grid + " --cache " + good).status, 0);
  const std::string bytes = read_text(good);
  struct Case {
    const char* name;
    std::string content;
    std::string extra;
    const char* message;
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x20;
  std::string version = bytes;
  version[8] = 7;
  const std::vector<Case> cases = {
      {"truncated", bytes.substr(0, 1000), "", "corrupt cache (file is 1000 bytes, expected"},
      {"flipped", flipped, "", "corrupt cache (data checksum mismatch)"},
      {"version", version, "", "cache format version 7, expected 1"},
      {"parameters", bytes, " --set mapping.iterations=3",
       "cache built from other inputs: mapping.iterations was 2, now 3"},
      {"empty", "", "", "corrupt cache"},
  };
  for (const auto& c : cases) {
    const std::string path = t.file(std::string(c.name) + ".map");
    test::write_text(path, c.content);
    auto r = run_uneven("map --terrain " + terrain + grid + c.extra + " --cache " + path +
                        " --no-rebuild");
    EXPECT_EQ(r.status, 2) << c.name;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << c.name << ": names the file";
    r = run_uneven("map --terrain " + terrain + grid + c.extra + " --cache " + path);
    EXPECT_EQ(r.status, 0) << c.name << r.err;
    EXPECT_NE(r.err.find("rebuilding"), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(run_uneven("map --quiet --terrain " + terrain + grid + c.extra + " --cache " + path +
                         " --no-rebuild")
                  .status,
              0)
        << c.name << ": the rebuilt cache is valid";
  }
}

TEST(Faults, TwoProcessesBuildingTheSameCacheLeaveOneValidCache) {
  TempDir t;
  const std::string terrain = corpus_dir() + "/small_hills.pcd";
  const std::string cmd = "map --quiet --terrain " + terrain +
                          " --set 'mapping.bounds=[-1, 1, -1, 1]' --cache " + t.file("shared.map");
  for (int round = 0; round < 3; ++round) {
    std::filesystem::remove(t.file("shared.map"));
    test::RunResult a, b;
    std::thread ta([&] { a = run_uneven(cmd + " --rebuild"); });
    std::thread tb([&] { b = run_uneven(cmd + " --rebuild"); });
    ta.join();
    tb.join();
    EXPECT_EQ(a.status, 0) << a.err;
    EXPECT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(run_uneven(cmd + " --no-rebuild").status, 0) << "round " << round;
    // No temporary files left beside it.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(t.path()))
      files += e.path().extension() == ".map" ? 1 : 0;
    EXPECT_EQ(files, 1);
  }
}

TEST(Faults, AFullDiskIsReportedNotSilent) {
  TempDir t;
  setenv("XDG_CACHE_HOME", t.file("cache").c_str(), 1);
  // Warm the cache, then limit the size of files the process may write (EFBIG, as a full disk).
  const std::string scenario = test::source_dir() + "/scenes/default.yaml";
  ASSERT_EQ(run_uneven("map --quiet --terrain " + scenario).status, 0);
  // 4 KiB: room for config.yaml, pairs.csv and meta.yaml, not for the 20 rows of runs.csv.
  const std::string cmd = "trap '' XFSZ; ulimit -f 4; '" + std::string(UNEVEN_BINARY) + "' bench " +
                          scenario + " --quiet --out " + t.file("out") + " >" + t.file("o") +
                          " 2>" + t.file("e");
  const int rc = std::system(("bash -c \"" + replace_all(cmd, "\"", "\\\"") + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  const std::string err = read_text(t.file("e"));
  EXPECT_EQ(WEXITSTATUS(rc), 1) << err;
  EXPECT_NE(err.find("runs.csv: write failed (disk full?)"), std::string::npos) << err;
  EXPECT_NE(err.find("rows of this session are in"), std::string::npos) << err;
  // What was written before the failure stays readable: whole rows only.
  const auto rows = split(read_text(t.file("out/runs.csv")), '\n');
  EXPECT_GT(rows.size(), 2u);
}

TEST(Faults, ARunawayOptimisationIsStoppedByItsBudgetAndTheBatchGoesOn) {
  TempDir t;
  setenv("XDG_CACHE_HOME", t.file("cache").c_str(), 1);
  const auto r =
      run_uneven("bench " + test::source_dir() + "/scenes/default.yaml --quiet --out " +
                 t.file("out") + " --set backend.time_limit_s=0.001 --set 'pairs_unused=1'");
  // (an unknown --set key is an input error: checked first)
  EXPECT_EQ(r.status, 2);
  const auto ok = run_uneven("bench " + test::source_dir() + "/scenes/default.yaml --quiet --out " +
                             t.file("out") + " --set backend.time_limit_s=0.001");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const std::string runs = read_text(t.file("out/runs.csv"));
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 21);  // header + 20 pairs
  EXPECT_NE(runs.find(",timeout,"), std::string::npos) << runs;
  EXPECT_EQ(runs.find(",ok,"), std::string::npos);
}

}  // namespace
}  // namespace uneven
