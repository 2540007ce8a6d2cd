// uneven bench / check / merge through the binary: the results folder, figures, the OMPL log
// and the regression gate. (Determinism across --jobs and shards, and resume after faults, are
// in test_bench_faults.cpp.)
#include "bench_fixture.hpp"

namespace uneven {
namespace {

TEST_F(BenchCli, WritesTheResultsFolderWithOneRowPerPairAndVariant) {
  const auto r = bench(dir("run"), "--jobs 2 --save-trajectories");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string runs = read_text(dir("run") + "/runs.csv");
  const auto lines = split(runs, '\n');
  EXPECT_EQ(
      lines[0].rfind(
          "variant,method,pair_id,sx,sy,syaw,gx,gy,gyaw,status,front_end_ms,back_end_ms,plan_ms,",
          0),
      0u);
  for (const char* col :
       {",length_m,", ",duration_s,", ",kappa_mean,", ",kappa_max,", ",max_vx,", ",max_ax,",
        ",max_ay,", ",min_cos_xi,", ",max_sigma,", ",max_rel_violation,", ",tracking_error_mean_m,",
        ",tracking_error_max_m,", ",tracking_error_rmse_m,", ",outer_iterations,",
        ",solver_result,"})
    EXPECT_NE(lines[0].find(col), std::string::npos) << col;
  EXPECT_EQ(comparable_rows(dir("run") + "/runs.csv").size(), 12u);
  EXPECT_EQ(runs.find("nan"), std::string::npos);
  const std::string summary = read_text(dir("run") + "/summary.csv");
  EXPECT_EQ(summary.rfind("variant,pairs,success_rate,plan_success_rate,ok,", 0), 0u) << summary;
  EXPECT_NE(summary.find("\nfull,6,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nflat,6,"), std::string::npos) << summary;
  EXPECT_EQ(split(read_text(dir("run") + "/pairs.csv"), '\n')[0], "pair_id,sx,sy,syaw,gx,gy,gyaw");
  const std::string meta = read_text(dir("run") + "/meta.yaml");
  for (const char* key :
       {"git_commit:", "host:", "cpu:", "frontend_seed:", "identity:", "start_time:", "end_time:"})
    EXPECT_NE(meta.find(key), std::string::npos) << key;
  EXPECT_NE(read_text(dir("run") + "/report.md").find("| full |"), std::string::npos);
  // The resolved configuration is a loadable base configuration.
  const auto plan = run_uneven("plan " + scenario() + " --quiet --config " + dir("run") +
                               "/config.yaml --out " + dir("p"));
  EXPECT_NE(plan.status, 2) << plan.err;
  // A trajectory per returned plan, in the format uneven track reads.
  bool any = false;
  for (const auto& e : std::filesystem::directory_iterator(dir("run") + "/trajectories")) {
    any = true;
    const auto tr = run_uneven("track " + scenario() + " --quiet --trajectory " +
                               e.path().string() + " --out " + dir("tr"));
    EXPECT_NE(tr.status, 2) << tr.err;
    EXPECT_NE(read_text(dir("tr") + "/metrics.csv").find("tracking_error_mean_m"),
              std::string::npos);
    break;
  }
  EXPECT_TRUE(any);
  // A second fresh run into the same folder is refused.
  const auto again = bench(dir("run"));
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("already holds a run"), std::string::npos) << again.err;
}

TEST_F(BenchCli, CheckPassesFailsAndNamesUnknownMetrics) {
  ASSERT_EQ(bench(dir("run")).status, 0);
  write_text(
      dir("pass.yaml"),
      "pairs: {min: 6}\nmax_rel_violation_max: {max: 10}\n"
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
    if (n.find("_profiles.png") != std::string::npos && is_png(e.path().string(), 10000))
      ++profiles;
    if (n.find("_tracking.png") != std::string::npos && is_png(e.path().string(), 10000))
      ++tracking;
  }
  EXPECT_EQ(profiles, 1);
  EXPECT_EQ(tracking, 1);
  EXPECT_NE(read_text(dir("run") + "/report.md").find("](figures/trajectories.png)"),
            std::string::npos);
  // The mapping figures, straight from the scenario.
  const int rc =
      shell("/usr/bin/python3 '" + test::source_dir() + "/scripts/plot_mapping.py' " + scenario() +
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
    if (std::getenv("CI"))
      FAIL() << parser << " missing (package ompl-demos, scripts/install_deps.sh)";
    GTEST_SKIP() << parser << " not installed (ompl-demos)";
  }
  ASSERT_EQ(shell(parser + " " + dir("run.log") + " -d " + dir("b.db") + " >/dev/null"), 0);
  // Every row is a run of its variant's planner configuration.
  ASSERT_EQ(shell("/usr/bin/python3 -c \"import sqlite3,sys; c=sqlite3.connect('" + dir("b.db") +
                  "'); n=c.execute('select count(*) from runs').fetchone()[0]; "
                  "p=c.execute('select count(*) from plannerConfigs').fetchone()[0]; sys.exit(0 if "
                  "(n, p) == (12, 2) else 1)\""),
            0);
}

TEST(Check, TheCommittedBaselinePassesTheCiThresholdsAndAWorseResultFails) {
  const std::string thresholds = test::source_dir() + "/results/thresholds/ci.yaml";
  const std::string baseline = test::source_dir() + "/results/baselines/ci/summary.csv";
  auto r = run_uneven("check " + baseline + " --thresholds " + thresholds);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" 0 failed"), std::string::npos) << r.out;
  // The same summary with the full model's success rate and tracking error made worse.
  TempDir t;
  const auto lines = split(read_text(baseline), '\n');
  const auto header = split(lines[0], ',');
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("tracking_error_mean_m"), header.size());
  std::string worse;
  for (const auto& line : lines) {
    if (line.empty()) continue;
    auto cells = split(line, ',');
    if (cells[0] == "full") {
      cells[col("success_rate")] = "0.5";
      cells[col("tracking_error_mean_m")] = "0.04";
    }
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    worse += joined + "\n";
  }
  write_text(t.file("summary.csv"), worse);
  r = run_uneven("check " + t.file("summary.csv") + " --thresholds " + thresholds);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("success_rate"), std::string::npos);
  EXPECT_NE(r.out.find(" 2 failed"), std::string::npos) << r.out;
}

TEST_F(BenchCli, BadScenarioVariantsAreInputErrors) {
  write_text(
      scenario(),
      "terrain: h.pcd\nmapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
      "pairs: {random: {count: 2, seed: 1}}\nvariants:\n  - {name: a, set: {backend.nosuch: 1}}\n");
  auto r = bench(dir("x"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("variant 'a'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("backend.nosuch"), std::string::npos) << r.err;
  write_text(scenario(), "terrain: h.pcd\ngrid: {backend.weight_time: []}\n");
  r = bench(dir("y"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("grid.backend.weight_time: expected a non-empty list"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace uneven
