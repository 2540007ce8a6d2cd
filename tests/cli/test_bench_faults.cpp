// The batch under faults and parallelism (issue 7 and 9): identical rows whatever --jobs and
// --shard are, no row lost or duplicated after SIGKILL or a cut row, a clean SIGINT. The
// sanitizer run of .ci/run leaves the BenchFaults suite out (heavy: minutes under ASan).
#include "bench_fixture.hpp"

namespace uneven {
namespace {

class BenchFaults : public BenchCli {};

TEST_F(BenchFaults, TheBulletPlantGivesTheSameRowsWhateverJobsIs) {
  const std::string bullet = "--set tracking.plant=bullet --save-trajectories ";
  ASSERT_EQ(bench(dir("one"), bullet + "--jobs 1").status, 0);
  ASSERT_EQ(bench(dir("two"), bullet + "--jobs 2").status, 0);
  const auto one = comparable_rows(dir("one") + "/runs.csv");
  EXPECT_EQ(one, comparable_rows(dir("two") + "/runs.csv"));
  ASSERT_EQ(bench(dir("kin"), "--jobs 2").status, 0);
  EXPECT_NE(one, comparable_rows(dir("kin") + "/runs.csv"));  // another robot, other errors
  // The bullet rows say how often wheels left the ground or slid; the kinematic rows leave it
  // empty.
  auto column = [](const std::string& runs_csv, const std::string& name) {
    const auto lines = split(read_text(runs_csv), '\n');
    const auto header = split(lines[0], ',');
    const auto at = std::find(header.begin(), header.end(), name);
    const auto err = std::find(header.begin(), header.end(), "tracking_error_mean_m");
    std::vector<std::string> cells;  // the column's cells of the tracked rows
    for (std::size_t i = 1; i < lines.size(); ++i) {
      if (lines[i].empty() || at == header.end()) continue;
      const auto row = split(lines[i], ',');
      if (!row[static_cast<std::size_t>(err - header.begin())].empty())
        cells.push_back(row[static_cast<std::size_t>(at - header.begin())]);
    }
    return cells;
  };
  const auto sliding = column(dir("one") + "/runs.csv", "wheels_sliding_share");
  ASSERT_FALSE(sliding.empty());
  for (const auto& cell : sliding) {
    const double share = parse_double(cell).value_or(-1.0);
    EXPECT_GE(share, 0.0) << cell;
    EXPECT_LE(share, 1.0) << cell;
  }
  const auto kin_sliding = column(dir("kin") + "/runs.csv", "wheels_sliding_share");
  ASSERT_FALSE(kin_sliding.empty());
  for (const auto& cell : kin_sliding) EXPECT_EQ(cell, "");
  // uneven track drives the bullet plant along an external trajectory CSV.
  for (const auto& e : std::filesystem::directory_iterator(dir("one") + "/trajectories")) {
    const auto tr =
        run_uneven("track " + scenario() + " --set tracking.plant=bullet --trajectory " +
                   e.path().string() + " --out " + dir("tr"));
    EXPECT_NE(tr.status, 2) << tr.err;
    EXPECT_NE(tr.out.find("plant        bullet"), std::string::npos) << tr.out;
    const auto kin = run_uneven("track " + scenario() + " --quiet --trajectory " +
                                e.path().string() + " --out " + dir("trk"));
    EXPECT_NE(kin.status, 2) << kin.err;
    EXPECT_NE(read_text(dir("tr") + "/metrics.csv"), read_text(dir("trk") + "/metrics.csv"));
    break;
  }
}

TEST_F(BenchFaults, JobsShardsAndMergeGiveTheSameRows) {
  ASSERT_EQ(bench(dir("one"), "--jobs 1").status, 0);
  ASSERT_EQ(bench(dir("two"), "--jobs 2").status, 0);
  EXPECT_EQ(comparable_rows(dir("one") + "/runs.csv"), comparable_rows(dir("two") + "/runs.csv"));
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(bench(dir("s" + std::to_string(k)), "--shard " + std::to_string(k) + "/3").status, 0);
  const auto s1 = comparable_rows(dir("s1") + "/runs.csv");
  EXPECT_EQ(s1.size(), 4u);  // pair ids 0 and 3 for both variants
  const auto m = run_uneven("merge " + dir("s1") + " " + dir("s2") + " " + dir("s3") + " --out " +
                            dir("merged"));
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(comparable_rows(dir("merged") + "/runs.csv"),
            comparable_rows(dir("one") + "/runs.csv"));
  EXPECT_NE(read_text(dir("merged") + "/summary.csv").find("\nfull,6,"), std::string::npos);
  // Overlapping shards are refused.
  const auto overlap = run_uneven("merge " + dir("s1") + " " + dir("one") + " --out " + dir("bad"));
  EXPECT_EQ(overlap.status, 2);
  EXPECT_NE(overlap.err.find("shards overlap"), std::string::npos) << overlap.err;
  EXPECT_EQ(run_uneven("bench " + scenario() + " --shard 3/2").status, 2);
}

TEST_F(BenchFaults, BenchWithoutArgumentsRunsTheDefaultScenario) {
  const int rc =
      shell("cd '" + test::source_dir() + "' && '" + std::string(UNEVEN_BINARY) +
            "' bench --quiet --out " + dir("default") + " >" + dir("o.txt") + " 2>" + dir("e.txt"));
  ASSERT_EQ(rc, 0) << read_text(dir("e.txt"));
  EXPECT_EQ(comparable_rows(dir("default") + "/runs.csv").size(), 20u);
  EXPECT_NE(read_text(dir("default") + "/summary.csv").find("\ndefault,20,"), std::string::npos);
  EXPECT_NE(read_text(dir("default") + "/meta.yaml").find("scenes/default.yaml"),
            std::string::npos);
}

TEST_F(BenchFaults, ResumeAfterAKillOrACutRowLosesAndDuplicatesNothing) {
  write_scenario(14);
  ASSERT_EQ(bench(dir("full"), "--jobs 2").status, 0);
  const auto expected = comparable_rows(dir("full") + "/runs.csv");
  ASSERT_EQ(expected.size(), 28u);

  // SIGKILL part-way, then resume.
  shell("timeout -s KILL 2 '" + std::string(UNEVEN_BINARY) + "' bench " + scenario() +
        " --quiet --jobs 2 --out " + dir("killed") + " >/dev/null 2>&1");
  const auto r = bench(dir("killed"), "--resume --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(comparable_rows(dir("killed") + "/runs.csv"), expected);

  // A row cut in the middle of its write (as a kill can leave it) is dropped and re-run.
  const std::string path = dir("full") + "/runs.csv";
  const std::string text = read_text(path);
  write_text(path, text.substr(0, text.size() - 25));
  const auto cut =
      run_uneven("bench " + scenario() + " --out " + dir("full") + " --resume --jobs 2");
  ASSERT_EQ(cut.status, 0) << cut.err;
  EXPECT_NE(cut.err.find("dropped an incomplete last row"), std::string::npos) << cut.err;
  EXPECT_EQ(comparable_rows(path), expected);

  // Another configuration is refused.
  const auto other = bench(dir("full"), "--resume --set backend.weight_time=400");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("config.yaml differs"), std::string::npos) << other.err;
}

TEST_F(BenchFaults, SigintFinishesTheRowsInFlightAndPrintsHowToResume) {
  // 120 rows: since the tracker got 5x cheaper (issue 33), 28 rows could all finish within the
  // second before the signal, which then arrived while the summary was written.
  write_scenario(60);
  const std::string out = dir("int");
  const int rc =
      shell("timeout --preserve-status -s INT 1 '" + std::string(UNEVEN_BINARY) + "' bench " +
            scenario() + " --jobs 2 --out " + out + " >" + dir("o.txt") + " 2>" + dir("e.txt"));
  const std::string err = read_text(dir("e.txt"));
  if (rc == 0)
    GTEST_SKIP() << "the batch finished before the signal (machine faster than expected)";
  EXPECT_EQ(rc, 130) << err;
  EXPECT_NE(err.find("resume with: uneven bench"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.csv"));
  const auto partial = comparable_rows(out + "/runs.csv");
  EXPECT_LT(partial.size(), 120u);
  ASSERT_EQ(bench(out, "--resume").status, 0);
  EXPECT_EQ(comparable_rows(out + "/runs.csv").size(), 120u);
}

}  // namespace
}  // namespace uneven
