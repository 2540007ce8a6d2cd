// uneven bench / check / merge through the binary: the results folder, determinism across
// --jobs, shards and merge, resume after a kill or SIGINT, and the regression gate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "test_support.hpp"
#include "uneven/core/text.hpp"

namespace uneven {
namespace {

using test::read_text;
using test::run_uneven;
using test::TempDir;
using test::write_text;

/// A small generated terrain and a scenario with two variants on 6 random pairs.
class BenchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("XDG_CACHE_HOME", t_.file("cache").c_str(), 1);
    const auto r = run_uneven("scene generate --kind hills --seed 2 --size 4.5 --density 400 --out " + t_.file("h.pcd"));
    ASSERT_EQ(r.status, 0) << r.err;
    write_scenario(6);
  }
  void write_scenario(int pairs) {
    write_text(scenario(),
               "name: small\nterrain: h.pcd\n"
               "mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
               "pairs:\n  random: {count: " + std::to_string(pairs) + ", seed: 3, min_distance_m: 1.5}\n"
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
std::vector<std::string> comparable_rows(const std::string& runs_csv) {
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

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

TEST_F(BenchCli, WritesTheResultsFolderWithOneRowPerPairAndVariant) {
  const auto r = bench(dir("run"), "--jobs 2 --save-trajectories");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string runs = read_text(dir("run") + "/runs.csv");
  const auto lines = split(runs, '\n');
  EXPECT_EQ(lines[0].rfind("variant,pair_id,sx,sy,syaw,gx,gy,gyaw,status,front_end_ms,back_end_ms,plan_ms,", 0), 0u);
  for (const char* col : {",length_m,", ",duration_s,", ",kappa_mean,", ",kappa_max,", ",max_vx,", ",max_ax,",
                          ",max_ay,", ",min_cos_xi,", ",max_sigma,", ",max_rel_violation,", ",tracking_error_mean_m,",
                          ",tracking_error_max_m,", ",tracking_error_rmse_m,", ",solver_iterations,"})
    EXPECT_NE(lines[0].find(col), std::string::npos) << col;
  EXPECT_EQ(comparable_rows(dir("run") + "/runs.csv").size(), 12u);
  EXPECT_EQ(runs.find("nan"), std::string::npos);
  const std::string summary = read_text(dir("run") + "/summary.csv");
  EXPECT_EQ(summary.rfind("variant,pairs,success_rate,plan_success_rate,ok,", 0), 0u) << summary;
  EXPECT_NE(summary.find("\nfull,6,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nflat,6,"), std::string::npos) << summary;
  EXPECT_EQ(split(read_text(dir("run") + "/pairs.csv"), '\n')[0], "pair_id,sx,sy,syaw,gx,gy,gyaw");
  const std::string meta = read_text(dir("run") + "/meta.yaml");
  for (const char* key : {"git_commit:", "host:", "cpu:", "frontend_seed:", "identity:", "start_time:", "end_time:"})
    EXPECT_NE(meta.find(key), std::string::npos) << key;
  EXPECT_NE(read_text(dir("run") + "/report.md").find("| full |"), std::string::npos);
  // The resolved configuration is a loadable base configuration.
  const auto plan = run_uneven("plan " + scenario() + " --quiet --config " + dir("run") + "/config.yaml --out " + dir("p"));
  EXPECT_NE(plan.status, 2) << plan.err;
  // A trajectory per returned plan, in the format uneven track reads.
  bool any = false;
  for (const auto& e : std::filesystem::directory_iterator(dir("run") + "/trajectories")) {
    any = true;
    const auto tr = run_uneven("track " + scenario() + " --quiet --trajectory " + e.path().string() + " --out " + dir("tr"));
    EXPECT_NE(tr.status, 2) << tr.err;
    EXPECT_NE(read_text(dir("tr") + "/metrics.csv").find("tracking_error_mean_m"), std::string::npos);
    break;
  }
  EXPECT_TRUE(any);
  // A second fresh run into the same folder is refused.
  const auto again = bench(dir("run"));
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("already holds a run"), std::string::npos) << again.err;
}

TEST_F(BenchCli, JobsShardsAndMergeGiveTheSameRows) {
  ASSERT_EQ(bench(dir("one"), "--jobs 1").status, 0);
  ASSERT_EQ(bench(dir("two"), "--jobs 2").status, 0);
  EXPECT_EQ(comparable_rows(dir("one") + "/runs.csv"), comparable_rows(dir("two") + "/runs.csv"));
  ASSERT_EQ(bench(dir("s1"), "--shard 1/2").status, 0);
  ASSERT_EQ(bench(dir("s2"), "--shard 2/2").status, 0);
  const auto s1 = comparable_rows(dir("s1") + "/runs.csv");
  EXPECT_EQ(s1.size(), 6u);  // pair ids 0, 2, 4 for both variants
  const auto m = run_uneven("merge " + dir("s1") + " " + dir("s2") + " --out " + dir("merged"));
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(comparable_rows(dir("merged") + "/runs.csv"), comparable_rows(dir("one") + "/runs.csv"));
  EXPECT_NE(read_text(dir("merged") + "/summary.csv").find("\nfull,6,"), std::string::npos);
  // Overlapping shards are refused.
  const auto overlap = run_uneven("merge " + dir("s1") + " " + dir("one") + " --out " + dir("bad"));
  EXPECT_EQ(overlap.status, 2);
  EXPECT_NE(overlap.err.find("shards overlap"), std::string::npos) << overlap.err;
  EXPECT_EQ(run_uneven("bench " + scenario() + " --shard 3/2").status, 2);
}

TEST_F(BenchCli, ResumeAfterAKillOrACutRowLosesAndDuplicatesNothing) {
  write_scenario(14);
  ASSERT_EQ(bench(dir("full"), "--jobs 2").status, 0);
  const auto expected = comparable_rows(dir("full") + "/runs.csv");
  ASSERT_EQ(expected.size(), 28u);

  // SIGKILL part-way, then resume.
  shell("timeout -s KILL 2 '" + std::string(UNEVEN_BINARY) + "' bench " + scenario() + " --quiet --jobs 2 --out " +
        dir("killed") + " >/dev/null 2>&1");
  const auto r = bench(dir("killed"), "--resume --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(comparable_rows(dir("killed") + "/runs.csv"), expected);

  // A row cut in the middle of its write (as a kill can leave it) is dropped and re-run.
  const std::string path = dir("full") + "/runs.csv";
  const std::string text = read_text(path);
  write_text(path, text.substr(0, text.size() - 25));
  const auto cut = run_uneven("bench " + scenario() + " --out " + dir("full") + " --resume --jobs 2");
  ASSERT_EQ(cut.status, 0) << cut.err;
  EXPECT_NE(cut.err.find("dropped an incomplete last row"), std::string::npos) << cut.err;
  EXPECT_EQ(comparable_rows(path), expected);

  // Another configuration is refused.
  const auto other = bench(dir("full"), "--resume --set backend.weight_time=400");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("config.yaml differs"), std::string::npos) << other.err;
}

TEST_F(BenchCli, SigintFinishesTheRowsInFlightAndPrintsHowToResume) {
  write_scenario(14);
  const std::string out = dir("int");
  const int rc = shell("timeout --preserve-status -s INT 2 '" + std::string(UNEVEN_BINARY) + "' bench " + scenario() +
                       " --jobs 2 --out " + out + " >" + dir("o.txt") + " 2>" + dir("e.txt"));
  const std::string err = read_text(dir("e.txt"));
  if (rc == 0) GTEST_SKIP() << "the batch finished before the signal (machine faster than expected)";
  EXPECT_EQ(rc, 130) << err;
  EXPECT_NE(err.find("resume with: uneven bench"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.csv"));
  const auto partial = comparable_rows(out + "/runs.csv");
  EXPECT_LT(partial.size(), 28u);
  ASSERT_EQ(bench(out, "--resume").status, 0);
  EXPECT_EQ(comparable_rows(out + "/runs.csv").size(), 28u);
}

TEST_F(BenchCli, CheckPassesFailsAndNamesUnknownMetrics) {
  ASSERT_EQ(bench(dir("run")).status, 0);
  write_text(dir("pass.yaml"), "pairs: {min: 6}\nmax_rel_violation_max: {max: 10}\n"
                               "variants:\n  full: {success_rate: {min: 0}}\nrows:\n  max_rel_violation: {max: 10}\n");
  auto r = run_uneven("check " + dir("run") + " --thresholds " + dir("pass.yaml"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos);
  EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
  write_text(dir("fail.yaml"), "pairs: {max: 5}\n");
  r = run_uneven("check " + dir("run") + " --thresholds " + dir("fail.yaml"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 passed, 2 failed"), std::string::npos) << r.out;
  write_text(dir("bad.yaml"), "succes_rate: {min: 0.5}\n");
  r = run_uneven("check " + dir("run") + " --thresholds " + dir("bad.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown metric 'succes_rate'"), std::string::npos) << r.err;
  write_text(dir("badv.yaml"), "variants:\n  nosuch: {pairs: {min: 1}}\n");
  r = run_uneven("check " + dir("run") + " --thresholds " + dir("badv.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("variant 'nosuch' is not in"), std::string::npos) << r.err;
}

/// A PNG signature and more than `min_bytes` of image.
bool is_png(const std::string& path, std::size_t min_bytes) {
  const std::string data = read_text(path);
  return data.size() > min_bytes && data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST_F(BenchCli, PlotsWriteNonEmptyFiguresAndTheReportLinksThem) {
  const auto r = bench(dir("run"), "--plots");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const char* f : {"trajectories", "distributions"}) {
    EXPECT_TRUE(is_png(dir("run") + "/figures/" + f + ".png", 10000)) << f;
    EXPECT_GT(std::filesystem::file_size(dir("run") + "/figures/" + f + ".svg"), 1000u) << f;
  }
  int profiles = 0, tracking = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir("run") + "/figures")) {
    const std::string n = e.path().filename().string();
    if (n.find("_profiles.png") != std::string::npos && is_png(e.path().string(), 10000)) ++profiles;
    if (n.find("_tracking.png") != std::string::npos && is_png(e.path().string(), 10000)) ++tracking;
  }
  EXPECT_EQ(profiles, 1);
  EXPECT_EQ(tracking, 1);
  EXPECT_NE(read_text(dir("run") + "/report.md").find("](figures/trajectories.png)"), std::string::npos);
  // The mapping figures, straight from the scenario.
  const int rc = shell("/usr/bin/python3 '" + test::source_dir() + "/scripts/plot_mapping.py' " + scenario() +
                       " --uneven '" + UNEVEN_BINARY + "' --out " + dir("map") + " >/dev/null");
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(is_png(dir("map") + "/mapping_yaw.png", 10000));
  EXPECT_TRUE(is_png(dir("map") + "/mapping_vs_yaw.png", 10000));
}

TEST_F(BenchCli, OmplLogIsReadByOmplsOwnParser) {
  const auto r = bench(dir("run"), "--ompl-log " + dir("run.log"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string log = read_text(dir("run.log"));
  EXPECT_EQ(log.rfind("uneven version ", 0), 0u);
  EXPECT_NE(log.find("\n2 planners\nuneven_full\n"), std::string::npos) << log.substr(0, 400);
  EXPECT_NE(log.find("\n6 runs\n"), std::string::npos);
  const std::string parser = "/usr/bin/ompl_benchmark_statistics";
  if (!std::filesystem::exists(parser)) {
    if (std::getenv("CI")) FAIL() << parser << " missing (package ompl-demos, scripts/install_deps.sh)";
    GTEST_SKIP() << parser << " not installed (ompl-demos)";
  }
  ASSERT_EQ(shell(parser + " " + dir("run.log") + " -d " + dir("b.db") + " >/dev/null"), 0);
  // Every row is a run of its variant's planner configuration.
  ASSERT_EQ(shell("/usr/bin/python3 -c \"import sqlite3,sys; c=sqlite3.connect('" + dir("b.db") +
                  "'); n=c.execute('select count(*) from runs').fetchone()[0]; "
                  "p=c.execute('select count(*) from plannerConfigs').fetchone()[0]; sys.exit(0 if (n, p) == (12, 2) else 1)\""),
            0);
}

TEST_F(BenchCli, BadScenarioVariantsAreInputErrors) {
  write_text(scenario(), "terrain: h.pcd\nmapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
                         "pairs: {random: {count: 2, seed: 1}}\nvariants:\n  - {name: a, set: {backend.nosuch: 1}}\n");
  auto r = bench(dir("x"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("variant 'a'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("backend.nosuch"), std::string::npos) << r.err;
  write_text(scenario(), "terrain: h.pcd\ngrid: {backend.weight_time: []}\n");
  r = bench(dir("y"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("grid.backend.weight_time: expected a non-empty list"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace uneven
