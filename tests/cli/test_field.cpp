// Field-scale maps through the command line: a map beyond mapping.memory_mb is tiled, answers
// queries as the whole map does, and its tile files survive a killed run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::test {
namespace {

std::string query_poses() {
  std::string csv = "x,y,yaw\n";
  for (double x = -4.9; x <= 4.9; x += 0.7)
    for (double y = -4.9; y <= 4.9; y += 0.9)
      csv +=
          std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(0.37 * x - y) + "\n";
  return csv;
}

/// A 10 m generated hills cloud (200 x 200 x 63 cells: 43 MB as a whole grid).
bool generate_hills(const std::string& path) {
  return run_uneven("scene generate --kind hills --size 10 --density 300 --out '" + path + "'")
             .status == 0;
}

TEST(FieldMap, ATiledMapAnswersAsTheWholeOneAndSurvivesAKilledPrebuild) {
  TempDir t;
  const std::string cloud = t.file("hills.pcd");
  ASSERT_TRUE(generate_hills(cloud));
  write_text(t.file("q.csv"), query_poses());
  const std::string base =
      "map --terrain '" + cloud + "' --set mapping.cache_dir='" + t.file("c") + "' ";
  const RunResult whole =
      run_uneven(base + "--query '" + t.file("q.csv") + "' --out '" + t.file("whole.csv") + "'");
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_EQ(whole.out.find("tiled"), std::string::npos) << whole.out;

  // 200 x 200 x 63 cells are 43 MB as a whole grid: tiled under a 1 MB budget.
  const std::string tiled_args = base + "--set mapping.memory_mb=1 ";
  const RunResult tiled = run_uneven(tiled_args + "--query '" + t.file("q.csv") + "' --out '" +
                                     t.file("tiled.csv") + "'");
  ASSERT_EQ(tiled.status, 0) << tiled.err;
  EXPECT_NE(tiled.out.find("MB as a whole grid > mapping.memory_mb 1:"), std::string::npos)
      << tiled.out;
  EXPECT_NE(tiled.out.find("estimated from"), std::string::npos) << tiled.out;
  const std::string expected = read_text(t.file("whole.csv"));
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(read_text(t.file("tiled.csv")), expected);

  // Prebuilds killed at several moments (while reading the cloud, while fitting, while
  // writing): whatever they left, a complete prebuild finds no damaged tile.
  for (const char* delay : {"0.4", "0.9", "1.5", "2.2"}) {
    const std::string cmd = "timeout -s KILL " + std::string(delay) + " '" + UNEVEN_BINARY + "' " +
                            tiled_args + "--prebuild-tiles >/dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    (void)rc;  // killed (137) or finished (0): both leave a usable folder
  }
  const RunResult prebuild = run_uneven(tiled_args + "--prebuild-tiles");
  ASSERT_EQ(prebuild.status, 0) << prebuild.err;
  EXPECT_NE(prebuild.out.find(" 0 damaged records skipped"), std::string::npos) << prebuild.out;
  EXPECT_EQ(prebuild.err.find("[warn"), std::string::npos) << prebuild.err;

  // Read back from the files: the same answers, and no cell fitted again.
  const RunResult again = run_uneven(tiled_args + "--prebuild-tiles --query '" + t.file("q.csv") +
                                     "' --out '" + t.file("again.csv") + "'");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find(": 0 cells fitted"), std::string::npos) << again.out;
  EXPECT_EQ(read_text(t.file("again.csv")), expected);

  // The folder is a cache like the others: listed, and removed by clean.
  const RunResult list = run_uneven("cache list --dir '" + t.file("c") + "'");
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find("tiled map, "), std::string::npos) << list.out;
  const RunResult clean = run_uneven("cache clean --all --dir '" + t.file("c") + "'");
  ASSERT_EQ(clean.status, 0) << clean.err;
  EXPECT_TRUE(std::filesystem::is_empty(t.file("c"))) << clean.out;

  // --prebuild-tiles on a map that fits is an input error, not a silent no-op.
  const RunResult fits = run_uneven(base + "--prebuild-tiles");
  EXPECT_EQ(fits.status, 2);
  EXPECT_NE(fits.err.find("fits mapping.memory_mb"), std::string::npos) << fits.err;
}

/// The rows of runs.csv without the timing columns (and the free-text message), sorted.
std::vector<std::string> untimed_rows(const std::string& path) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  std::vector<bool> keep;
  {
    std::istringstream h(line);
    std::string name;
    while (std::getline(h, name, ','))
      keep.push_back(name.find("_ms") == std::string::npos && name != "message");
  }
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string field, kept;
    for (std::size_t i = 0; i < keep.size() && std::getline(r, field, ','); ++i)
      if (keep[i]) kept += field + ",";
    rows.push_back(kept);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

TEST(FieldMap, PlansOnATiledMapAreThoseOfTheWholeMap) {
  TempDir t;
  const std::string cloud = t.file("hills.pcd");
  ASSERT_TRUE(generate_hills(cloud));
  // Pairs from a file (random ones are drawn differently on a tiled map, whose regions are not
  // labelled), the same for both runs.
  write_text(t.file("pairs.csv"),
             "sx,sy,syaw,gx,gy,gyaw\n1.825,-4.525,-2.0977,-3.975,1.175,0.5736\n0.425,0.525,2.5954,"
             "-2.625,1.725,-3.0132\n-2.425,4.575,1.8378,4.725,3.225,-0.0405\n-1.525,-0.325,-1.7941,"
             "-4.725,4.075,-2.654\n2.825,-0.725,-1.5388,-1.825,1.275,-0.853\n1.325,-4.675,0.2789,"
             "-4.725,1.275,0.8348\n");
  write_text(t.file("s.yaml"), "name: s\nterrain: hills.pcd\npairs:\n  file: pairs.csv\n");
  const std::string base =
      "bench '" + t.file("s.yaml") + "' --jobs 2 --set mapping.cache_dir='" + t.file("c") + "' ";
  const RunResult whole = run_uneven(base + "--out '" + t.file("whole") + "'");
  ASSERT_EQ(whole.status, 0) << whole.err;
  const RunResult tiled =
      run_uneven(base + "--set mapping.memory_mb=2 --out '" + t.file("tiled") + "'");
  ASSERT_EQ(tiled.status, 0) << tiled.err;
  EXPECT_NE(tiled.out.find("cells fitted"), std::string::npos) << tiled.out;
  const auto a = untimed_rows(t.file("whole/runs.csv"));
  const auto b = untimed_rows(t.file("tiled/runs.csv"));
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a, b);
  // Not all failures: the comparison covers real trajectories.
  EXPECT_NE(read_text(t.file("whole/runs.csv")).find(",ok,"), std::string::npos);
}

TEST(SceneTile, MirroredCopiesMeetAtTheirEdgesRotatedAndShifted) {
  // A 2 m plane tilted along x, tiled 3 x 2: the mirrored middle column runs downhill where its
  // neighbours run uphill, so the whole is a zigzag in x whose copies share their edge heights;
  // then a quarter turn and a UTM shift. Every point of the input appears six times.
  TempDir t;
  ASSERT_EQ(run_uneven("scene generate --kind plane --tilt 0.2 --size 2 --density 100 --out " +
                       t.file("p.pcd"))
                .status,
            0);
  const auto r = run_uneven("scene tile --terrain " + t.file("p.pcd") +
                            " --tiles 3,2 --rotate 1.5707963267948966 --origin 600000,5000000,300 "
                            "--out " +
                            t.file("f.pcd"));
  ASSERT_EQ(r.status, 0) << r.err;
  const terrain::WorldCloud in = terrain::load_cloud(t.file("p.pcd"));
  const terrain::WorldCloud out = terrain::load_cloud(t.file("f.pcd"));
  ASSERT_EQ(out.points.size(), 6 * in.points.size());
  double x0 = 1e300, x1 = -1e300, zmin = 1e300, zmax = -1e300;
  for (const auto& p : in.points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }
  const double w = x1 - x0;
  // After the quarter turn the tiled x runs along y; the whole (3 w by 2 h) is centred on the
  // origin. The height at tiled coordinate u is the plane's at the mirrored position: at the
  // tile edges u = w and 2 w the neighbours agree (zmax at u = w, zmin at u = 2 w here).
  double worst = 0.0;
  for (const auto& p : out.points) {
    const double u = (p.y - 5000000.0) + 1.5 * w;  // tiled x from the whole's start
    const double v = -(p.x - 600000.0);            // tiled y, centred
    EXPECT_LT(std::abs(v), 2.0 * w / 2 + 1e-6);
    const int tile = std::min(2, static_cast<int>(u / w));
    const double local = u - tile * w;
    const double xin = tile % 2 ? x1 - local : x0 + local;
    const double z_expected = zmin + (xin - x0) / w * (zmax - zmin) + 300.0;
    worst = std::max(worst, std::abs(p.z - z_expected));
  }
  EXPECT_LT(worst, 0.02);  // the plane's own jitter and float storage of the input
  const auto bad = run_uneven("scene tile --terrain " + t.file("p.pcd") + " --tiles 0,2 --out " +
                              t.file("g.pcd"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--tiles: expected NX,NY between 1 and 10000"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace uneven::test
