// Batches a user can trust (issue 18): statuses that machine load cannot change, --jobs 0 from
// the CPUs the process may use, partial results refused unless asked for, --resume that starts a
// missing run, and no shell between the tool and its helpers.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "bench_fixture.hpp"

namespace uneven {
namespace {

class Batches : public BenchCli {};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}

std::string meta_value(const std::string& dir, const std::string& key) {
  for (const auto& line : split(read_text(dir + "/meta.yaml"), '\n'))
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

TEST_F(Batches, PausingTheProcessChangesNoStatus) {
  // Tight safety nets and a process stopped for 0.6 s at a time while pairs are in flight: a
  // wall-clock net would turn those pairs into timeouts; CPU time does not move while stopped.
  write_text(scenario(),
             "name: small\nterrain: h.pcd\n"
             "mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
             "frontend: {max_iterations: 1500, time_limit_s: 0.4}\nbackend: {time_limit_s: 0.4}\n"
             "bench: {pair_timeout_s: 1.0}\n"
             "pairs:\n  random: {count: 6, seed: 3, min_distance_m: 1.5}\n");
  ASSERT_EQ(bench(dir("alone"), "--jobs 1").status, 0);
  const std::string args = "bench " + scenario() + " --quiet --out " + dir("paused") + " --jobs 4";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c",
          ("exec '" + std::string(UNEVEN_BINARY) + "' " + args + " >/dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  for (int i = 0; i < 200 && waitpid(pid, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(pid, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    kill(pid, SIGCONT);
  }
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(comparable_rows(dir("alone") + "/runs.csv"),
            comparable_rows(dir("paused") + "/runs.csv"));
  EXPECT_EQ(read_text(dir("paused") + "/runs.csv").find(",timeout,"), std::string::npos);
}

TEST_F(Batches, JobsZeroMeansTheCpusThisProcessMayUse) {
  int rc = shell("taskset -c 0 '" + std::string(UNEVEN_BINARY) + "' bench " + scenario() +
                 " --quiet --out " + dir("one_cpu") + " >/dev/null 2>&1");
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(meta_value(dir("one_cpu"), "jobs"), "1");
  rc = shell("SLURM_CPUS_PER_TASK=3 '" + std::string(UNEVEN_BINARY) + "' bench " + scenario() +
             " --quiet --out " + dir("slurm") + " >/dev/null 2>&1");
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(meta_value(dir("slurm"), "jobs"), "3");
}

TEST_F(Batches, ResumeOnAMissingFolderStartsTheRun) {
  const auto r = bench(dir("fresh"), "--resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(comparable_rows(dir("fresh") + "/runs.csv").size(), 12u);
  EXPECT_EQ(meta_value(dir("fresh"), "resumed"), "false");
}

TEST_F(Batches, MergeAndCheckRefusePartialSetsUnlessAsked) {
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(bench(dir("s" + std::to_string(k)), "--shard " + std::to_string(k) + "/4").status, 0);
  write_text(dir("t.yaml"), "success_rate: {min: 0.0}\n");
  // One shard alone is not the run.
  auto r = run_uneven("check " + dir("s1") + " --thresholds " + dir("t.yaml"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("holds shard 1/4 only"), std::string::npos) << r.err;
  // Three of four shards are refused, naming the missing one.
  const std::string three = dir("s1") + " " + dir("s2") + " " + dir("s3");
  r = run_uneven("merge " + three + " --out " + dir("m3"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("shards missing: 4/4"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir("m3") + "/runs.csv"));
  // --allow-partial merges them and marks the result everywhere.
  r = run_uneven("merge " + three + " --out " + dir("m3") + " --allow-partial");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(meta_value(dir("m3"), "complete"), "false");
  // Every row of the summary says complete: false.
  const auto lines = split(read_text(dir("m3") + "/summary.csv"), '\n');
  const auto header = split(lines[0], ',');
  const std::size_t k = std::find(header.begin(), header.end(), "complete") - header.begin();
  ASSERT_LT(k, header.size()) << lines[0];
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (!lines[i].empty()) {
      EXPECT_EQ(split(lines[i], ',')[k], "false") << lines[i];
    }
  }
  EXPECT_NE(read_text(dir("m3") + "/report.md").find("**Incomplete**"), std::string::npos);
  EXPECT_NE(read_text(dir("m3") + "/report.md").find("# Benchmark report: s (merged from 3"),
            std::string::npos)
      << read_text(dir("m3") + "/report.md").substr(0, 200);
  r = run_uneven("check " + dir("m3") + " --thresholds " + dir("t.yaml"));
  EXPECT_EQ(r.status, 1) << r.err;
  r = run_uneven("check " + dir("m3") + " --thresholds " + dir("t.yaml") + " --allow-partial");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("is incomplete"), std::string::npos) << r.err;
  // All four: complete, and the gate runs.
  ASSERT_EQ(bench(dir("s4"), "--shard 4/4").status, 0);
  r = run_uneven("merge " + three + " " + dir("s4") + " --out " + dir("m4"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(meta_value(dir("m4"), "complete"), "true");
  EXPECT_EQ(run_uneven("check " + dir("m4") + " --thresholds " + dir("t.yaml")).status, 0);
}

TEST_F(Batches, AnInterruptedRunIsRefusedByCheckAndMerge) {
  ASSERT_EQ(bench(dir("run")).status, 0);
  // What SIGINT leaves: the summary of the rows written, and interrupted: true.
  std::string meta = read_text(dir("run") + "/meta.yaml");
  meta.replace(meta.find("interrupted: false"), 18, "interrupted: true");
  write_text(dir("run") + "/meta.yaml", meta);
  write_text(dir("t.yaml"), "success_rate: {min: 0.0}\n");
  auto r = run_uneven("check " + dir("run") + " --thresholds " + dir("t.yaml"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("was interrupted"), std::string::npos) << r.err;
  r = run_uneven("merge " + dir("run") + " --out " + dir("m"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("was interrupted"), std::string::npos) << r.err;
}

TEST_F(Batches, AFolderNameWithShellSyntaxRunsNoCommand) {
  // Quotes, ';', '$( )', spaces and a newline: the plotting script gets the name as one
  // argument, and the name reaches no shell.
  const std::string name = "x'; touch pwned; echo '$(touch pwned2) a\nb";
  const std::string out = t_.file(name);
  const std::string quoted = "'" + replace_all(out, "'", "'\\''") + "'";
  auto r = run_uneven("bench " + scenario() + " --quiet --plots --out " + quoted);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists("pwned"));
  EXPECT_FALSE(std::filesystem::exists(t_.file("pwned")));
  EXPECT_FALSE(std::filesystem::exists("pwned2"));
  EXPECT_TRUE(std::filesystem::exists(out + "/figures/trajectories.png"));
  // The folder reads back: resume finds every row done.
  r = run_uneven("bench " + scenario() + " --quiet --resume --out " + quoted);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0 rows written this session"), std::string::npos) << r.out;
}

TEST_F(Batches, ASweepOverTwoKeysReadsByParameterAndGatesAgainstABaseline) {
  write_text(scenario(),
             "name: small\nterrain: h.pcd\n"
             "mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}\n"
             "frontend: {max_iterations: 1500, time_limit_s: 600}\nbackend: {time_limit_s: 600}\n"
             "pairs:\n  random: {count: 6, seed: 3, min_distance_m: 1.5}\n"
             "grid: {backend.weight_time: [100, 500], backend.weight_jerk: [1, 2]}\n");
  auto r = bench(dir("sweep"), "--pairs 3 --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = read_text(dir("sweep") + "/summary.csv");
  const std::string header = summary.substr(0, summary.find('\n'));
  EXPECT_NE(header.find(",duration_s_mean,length_m_mean,"), std::string::npos) << header;
  EXPECT_NE(header.find(",complete,backend.weight_time,backend.weight_jerk"), std::string::npos)
      << header;
  // Short names, and the swept values in their columns; --pairs set the count.
  EXPECT_NE(summary.find("\nweight_time=500 weight_jerk=2,3,"), std::string::npos) << summary;
  EXPECT_NE(summary.find(",true,500,2\n"), std::string::npos) << summary;
  // Relative thresholds against a baseline folder: the run against itself passes...
  write_text(dir("rel.yaml"),
             "success_rate: {min_ratio: 1.0}\nduration_s_mean: {max_ratio: 1.0}\n");
  r = run_uneven("check " + dir("sweep") + " --thresholds " + dir("rel.yaml") + " --baseline " +
                 dir("sweep"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("8 passed, 0 failed"), std::string::npos) << r.out;
  // ... and against a baseline whose trajectories were 10 % shorter, the durations fail.
  std::filesystem::create_directories(dir("base"));
  std::string base = summary;
  const auto lines = split(summary, '\n');
  const auto cols = split(lines[0], ',');
  const std::size_t k = std::find(cols.begin(), cols.end(), "duration_s_mean") - cols.begin();
  base = lines[0] + "\n";
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    auto cells = split(lines[i], ',');
    cells[k] = std::to_string(std::stod(cells[k]) * 0.9);
    for (std::size_t j = 0; j < cells.size(); ++j) base += (j ? "," : "") + cells[j];
    base += "\n";
  }
  write_text(dir("base") + "/summary.csv", base);
  r = run_uneven("check " + dir("sweep") + " --thresholds " + dir("rel.yaml") + " --baseline " +
                 dir("base"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("4 passed, 4 failed"), std::string::npos) << r.out;
  // Ratio bounds without a baseline, and a typo, are input errors with their line.
  r = run_uneven("check " + dir("sweep") + " --thresholds " + dir("rel.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rel.yaml:1: success_rate: min_ratio/max_ratio need --baseline"),
            std::string::npos)
      << r.err;
  write_text(dir("typo.yaml"), "ok: {min: 0}\nsucces_rate: {min: 0.5}\n");
  r = run_uneven("check " + dir("sweep") + " --thresholds " + dir("typo.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("typo.yaml:2: unknown metric 'succes_rate'"), std::string::npos) << r.err;
}

TEST_F(Batches, AnUnwritableCacheLocationWarnsAndChangesNoResult) {
  ASSERT_EQ(bench(dir("cached")).status, 0);
  // A cache folder below a regular file cannot be created, whoever runs the test (root too).
  write_text(dir("file"), "");
  const auto r = run_uneven("bench " + scenario() + " --out " + dir("uncached") +
                            " --set mapping.cache_dir=" + dir("file") + "/caches");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("continuing without caching"), std::string::npos) << r.err;
  EXPECT_EQ(comparable_rows(dir("cached") + "/runs.csv"),
            comparable_rows(dir("uncached") + "/runs.csv"));
  // `uneven cache list` finds the caches of the first run in the test's cache folder.
  const auto list = run_uneven("cache list");
  EXPECT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find(" caches, "), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("80 x 80 x 16 cells"), std::string::npos) << list.out;
  EXPECT_EQ(run_uneven("cache clean").status, 2);  // neither --older-than nor --all
}

TEST_F(Batches, TheReadmesGnuParallelRecipeRunsVerbatim) {
  // The lines of the README's recipe, with the scenario and output folder of this test.
  std::string recipe;
  for (const auto& line : split(read_text(test::source_dir() + "/README.md"), '\n')) {
    const std::string l = trim(line);
    if (l.rfind("parallel -j", 0) == 0 || l.rfind("uneven merge shards/", 0) == 0)
      recipe += l + "\n";
  }
  ASSERT_NE(recipe.find("parallel -j"), std::string::npos) << "the README lost its recipe";
  ASSERT_NE(recipe.find("uneven merge"), std::string::npos);
  recipe = replace_all(recipe, "scenes/mountain.yaml", scenario());
  recipe = replace_all(recipe, "results/runs/mountain-merged", dir("merged"));
  write_text(dir("recipe.sh"), "set -e\n" + recipe);
  const std::string bin = std::filesystem::path(UNEVEN_BINARY).parent_path().string();
  const int rc = shell("cd '" + t_.path() + "' && PATH='" + bin + "':$PATH bash recipe.sh >" +
                       dir("o.txt") + " 2>&1 </dev/null");
  ASSERT_EQ(rc, 0) << read_text(dir("o.txt"));
  ASSERT_EQ(bench(dir("whole"), "--jobs 2").status, 0);
  EXPECT_EQ(comparable_rows(dir("merged") + "/runs.csv"),
            comparable_rows(dir("whole") + "/runs.csv"));
  EXPECT_EQ(meta_value(dir("merged"), "complete"), "true");
}

}  // namespace
}  // namespace uneven
