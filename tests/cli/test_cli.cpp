// End-to-end tests of the uneven binary: exit statuses, messages and files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "test_support.hpp"
#include "uneven/metrics/record.hpp"

namespace uneven {
namespace {

using test::run_uneven;
using test::TempDir;

const char* const kSmallMap = "--set 'mapping.bounds=[-1, 1, -1, 1]' --set mapping.yaw_cells=8";

TEST(Readme, ItsFirstFigureIsLinkedAndIsAPicture) {
  // The first look (issue 34): an image link near the top of the README whose file is committed
  // and is a PNG; the README stays within 350 lines.
  const std::string readme = test::read_text(test::source_dir() + "/README.md");
  const std::string link = "](results/figures/first-look/trajectories.png)";
  const std::size_t at = readme.find(link);
  ASSERT_NE(at, std::string::npos) << "the README does not link its first figure";
  EXPECT_LT(std::count(readme.begin(), readme.begin() + static_cast<std::ptrdiff_t>(at), '\n'), 20)
      << "the figure is not at the top";
  EXPECT_EQ(readme.rfind("![", at), readme.rfind('[', at) - 1);  // an image, not a plain link
  const std::string png =
      test::read_text(test::source_dir() + "/results/figures/first-look/trajectories.png");
  ASSERT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_LE(std::count(readme.begin(), readme.end(), '\n'), 350);
}

TEST(Cli, VersionAndHelp) {
  auto r = run_uneven("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("uneven 0."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("commit"), std::string::npos);
  for (const char* cmd : {"map", "plan", "bench", "check", "merge", "track", "scene generate"}) {
    r = run_uneven(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("--config"), std::string::npos) << cmd;
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_uneven("").status, 2);
  EXPECT_EQ(run_uneven("frobnicate").status, 2);
  EXPECT_EQ(run_uneven("map").status, 2);  // --terrain is required
  EXPECT_EQ(run_uneven("map --terrain x.pcd --jobs -3").status, 2);
}

TEST(Cli, SceneThenMapThenQueryAndExport) {
  TempDir t;
  auto r = run_uneven("scene generate --kind hills --seed 3 --size 2.5 --density 900 --out " +
                      t.file("h.pcd"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string cache = t.file("h.map");
  r = run_uneven("map --terrain " + t.file("h.pcd") + " " + kSmallMap + " --cache " + cache);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("40 x 40 x 8 = 12800 cells"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("built"), std::string::npos) << r.out;
  r = run_uneven("map --terrain " + t.file("h.pcd") + " " + kSmallMap + " --cache " + cache);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("loaded"), std::string::npos) << r.out;

  test::write_text(t.file("q.csv"), "x,y,yaw\n0.1,0.2,0.3\n5,5,0\n");
  r = run_uneven("map --terrain " + t.file("h.pcd") + " " + kSmallMap + " --cache " + cache +
                 " --query " + t.file("q.csv") + " --out " + t.file("v.csv") + " --export-ply " +
                 t.file("m.ply") + " --yaw 0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string values = test::read_text(t.file("v.csv"));
  EXPECT_EQ(values.rfind("x,y,yaw,z,zb_x,zb_y,zb_z,sigma,traversable,in_map\n", 0), 0u) << values;
  EXPECT_NE(values.find("\n5,5,0,,,,,,0,0\n"), std::string::npos) << values;
  EXPECT_NE(r.err.find("outside the map"), std::string::npos) << r.err;
  const std::string ply = test::read_text(t.file("m.ply"));
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian", 0), 0u);
  EXPECT_NE(ply.find("element vertex 1600"), std::string::npos);
}

TEST(Cli, StaleCacheWarnsAndRebuildsOrRefuses) {
  TempDir t;
  ASSERT_EQ(
      run_uneven("scene generate --kind plane --size 2.5 --density 400 --out " + t.file("p.pcd"))
          .status,
      0);
  const std::string base =
      "map --terrain " + t.file("p.pcd") + " " + kSmallMap + " --cache " + t.file("p.map");
  ASSERT_EQ(run_uneven(base).status, 0);
  auto r = run_uneven(base + " --set mapping.iterations=3 --no-rebuild");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mapping.iterations was 2, now 3"), std::string::npos) << r.err;
  r = run_uneven(base + " --set mapping.iterations=3");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("rebuilding"), std::string::npos) << r.err;
  // A corrupted cache is rebuilt, not used.
  std::string bytes = test::read_text(t.file("p.map"));
  bytes[bytes.size() - 100] ^= 1;
  test::write_text(t.file("p.map"), bytes);
  r = run_uneven(base + " --set mapping.iterations=3");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
}

TEST(Cli, BadInputExitsTwoWithAMessage) {
  TempDir t;
  auto r = run_uneven("map --terrain " + t.file("none.pcd"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("none.pcd: terrain file not found"), std::string::npos) << r.err;
  test::write_text(t.file("s.yaml"), "terrain: t.pcd\nmapping:\n  ellipsoid: [0.2, -0.1, 0.1]\n");
  r = run_uneven("map --terrain " + t.file("s.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mapping.ellipsoid"), std::string::npos) << r.err;
  r = run_uneven("map --terrain x.pcd --set limits.nope=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
  r = run_uneven("scene generate --kind moon --out " + t.file("m.pcd"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hills, crater"), std::string::npos) << r.err;
}

/// A small scenario: a 4 x 4 m plane tilted by 0.1 rad with a steep hill at (1, 1).
std::string small_scenario(const TempDir& t) {
  const std::string cloud = t.file("p.pcd");
  if (run_uneven("scene generate --kind plane --tilt 0.1 --size 4.6 --density 400 --out " + cloud)
          .status != 0)
    return "";
  test::write_text(
      t.file("s.yaml"),
      "name: small\nterrain: p.pcd\nmapping:\n  bounds: [-2, 2, -2, 2]\n  yaw_cells: 32\n"
      // Budgets decide, not the clock (sanitizer builds are slow).
      "frontend:\n  time_limit_s: 300\nbackend:\n  time_limit_s: 300\n"
      "pairs:\n  list:\n    - {start: [-1.5, -1.0, 0.2], goal: [1.5, 0.5, 0.3]}\n");
  return t.file("s.yaml");
}

TEST(Cli, PlanWritesTrajectoryAndMetrics) {
  TempDir t;
  const std::string sc = small_scenario(t);
  ASSERT_FALSE(sc.empty());
  auto r = run_uneven("plan " + sc + " --pair 0 --out " + t.file("out"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("status       ok"), std::string::npos) << r.out;
  const std::string traj = test::read_text(t.file("out/trajectory.csv"));
  EXPECT_EQ(traj.rfind("t,x,y,z,yaw,vx,ax,ay,kappa,cos_xi,sigma\n", 0), 0u);
  EXPECT_GT(std::count(traj.begin(), traj.end(), '\n'), 100);
  const std::string metrics = test::read_text(t.file("out/metrics.csv"));
  EXPECT_NE(metrics.find(
                "\ndefault,proposed,0,-1.500000,-1.000000,0.200000,1.500000,0.500000,0.300000,ok,"),
            std::string::npos)
      << metrics;
  // Explicit poses.
  r = run_uneven("plan " + sc + " --start=-1.5,0,0 --goal=1.5,0.2,0 --out " + t.file("out2"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
}

TEST(Cli, AStalledStretchAtACuspIsRescuedWithTwiceThePieces) {
  // Desert pair 85 with front-end seed 2 (issue 33): its 1.03 m forward stretch between two
  // reverses stalls at a side-slip residual of 1.4e-3 (tolerance 1e-3) with 3 x-y pieces, from
  // the fifth outer iteration to the twentieth; re-solved from that result with 6 it converges.
  UNEVEN_REQUIRE_SHARED(desert, "scenes/desert.pcd");
  TempDir t;
  const std::string plan =
      "plan " + test::source_dir() + "/scenes/desert.yaml --pair 85 --set frontend.seed=2 --out ";
  const auto stalled = run_uneven(plan + t.file("a") + " --set backend.stall_refinements=0");
  ASSERT_EQ(stalled.status, 1) << stalled.err;  // a plan that is not ok
  EXPECT_NE(stalled.out.find("status       not_converged: segment 2/3 (forward): residual"),
            std::string::npos)
      << stalled.out;
  const auto rescued = run_uneven(plan + t.file("b"));
  ASSERT_EQ(rescued.status, 0) << rescued.err;
  EXPECT_NE(rescued.out.find("status       ok: converged in 3 segments"), std::string::npos)
      << rescued.out;
}

TEST(Cli, EveryMethodWritesTheSameFilesAndRows) {
  TempDir t;
  const std::string sc = small_scenario(t);
  ASSERT_FALSE(sc.empty());
  const std::vector<std::string> files = {"config.yaml", "path.csv", "trajectory.csv",
                                          "tracking.csv", "metrics.csv"};
  for (const std::string method : {"proposed", "wang", "krusi", "putn"}) {
    const std::string out = t.file("out-" + method);
    // Krüsi's method timed by this tool's speed profile; untimed below.
    const std::string extra =
        method == "krusi" ? " --set methods.krusi.speed_profile=curvature_limited" : "";
    const auto r =
        run_uneven("plan " + sc + " --pair 0 --set method=" + method + extra + " --out " + out);
    // A competitor's output beyond a limit is a planning outcome (exit 1), never an error.
    ASSERT_TRUE(r.status == 0 || r.status == 1) << method << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find("method       " + method), std::string::npos) << r.out;
    for (const auto& f : files)
      EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << method << ": " << f << "\n" << r.out;
    const std::string traj = test::read_text(out + "/trajectory.csv");
    EXPECT_EQ(traj.rfind("t,x,y,z,yaw,vx,ax,ay,kappa,cos_xi,sigma\n", 0), 0u) << method;
    EXPECT_GT(std::count(traj.begin(), traj.end(), '\n'), 100) << method;
    const std::string metrics = test::read_text(out + "/metrics.csv");
    EXPECT_NE(metrics.find("\ndefault," + method + ",0,"), std::string::npos) << metrics;
    EXPECT_NE(test::read_text(out + "/config.yaml").find("method: " + method), std::string::npos);
  }
  // Untimed (Krüsi's own): the path and its curvature, nothing to track.
  const auto r = run_uneven("plan " + sc + " --pair 0 --set method=krusi --out " + t.file("k"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(t.file("k/path.csv")));
  EXPECT_FALSE(std::filesystem::exists(t.file("k/trajectory.csv")));
  EXPECT_FALSE(std::filesystem::exists(t.file("k/tracking.csv")));
  const auto rows = metrics::read_csv(t.file("k/metrics.csv"));
  ASSERT_EQ(rows.rows.size(), 1u);
  const auto& row = rows.rows[0];
  EXPECT_EQ(row[static_cast<std::size_t>(rows.column("method"))], "krusi");
  EXPECT_FALSE(row[static_cast<std::size_t>(rows.column("kappa_mean"))].empty());
  EXPECT_FALSE(row[static_cast<std::size_t>(rows.column("length_m"))].empty());
  EXPECT_TRUE(row[static_cast<std::size_t>(rows.column("duration_s"))].empty());
  EXPECT_TRUE(row[static_cast<std::size_t>(rows.column("tracking_error_mean_m"))].empty());
}

TEST(Cli, PlanInputErrorsAndOutcomes) {
  TempDir t;
  const std::string sc = small_scenario(t);
  ASSERT_FALSE(sc.empty());
  auto r = run_uneven("plan " + sc + " --start=-9,0,0 --goal=1,0,0 --out " + t.file("o"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--start (-9, 0) is outside the map"), std::string::npos) << r.err;
  r = run_uneven("plan " + sc + " --start=0,0,0 --goal=0,0,0 --out " + t.file("o"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("equals"), std::string::npos) << r.err;
  r = run_uneven("plan " + sc + " --start=0,0 --goal=1,0,0 --out " + t.file("o"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expected X,Y,YAW"), std::string::npos) << r.err;
  r = run_uneven("plan " + sc + " --start=0,nan,0 --goal=1,0,0 --out " + t.file("o"));
  EXPECT_EQ(r.status, 2);
  r = run_uneven("plan " + sc + " --pair 5 --out " + t.file("o"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--pair 5"), std::string::npos) << r.err;
  // A goal facing the map border 5 cm from it cannot be reached driving forward: a planning
  // outcome (exit 1, a status row), not an input error. (Reversing, the default, reaches it.)
  r = run_uneven("plan " + sc + " --start=-1,0,0 --goal=1.95,0,3.14159 --out " + t.file("o3") +
                 " --set frontend.state_space=dubins");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  const std::string metrics = test::read_text(t.file("o3/metrics.csv"));
  EXPECT_TRUE(metrics.find(",no_path,") != std::string::npos ||
              metrics.find(",invalid_goal,") != std::string::npos ||
              metrics.find(",timeout,") != std::string::npos)
      << metrics;
}

}  // namespace
}  // namespace uneven
