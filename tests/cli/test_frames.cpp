// Frames (CONTRACT.md section 12): a cloud in UTM-like coordinates plans like the same cloud at
// the origin, every pose the user reads is in the cloud's frame, and millimetres survive.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "test_support.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

namespace uneven {
namespace {

using test::run_uneven;
using test::TempDir;

using Row = std::map<std::string, std::string>;

/// runs.csv (or pairs.csv) as rows keyed by column name.
std::vector<Row> read_rows(const std::string& path) {
  const auto lines = split(test::read_text(path), '\n');
  std::vector<Row> rows;
  if (lines.empty()) return rows;
  const auto header = split(lines[0], ',');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto cells = split(lines[i], ',');
    Row r;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) r[header[k]] = cells[k];
    rows.push_back(r);
  }
  // Rows are written as pairs finish (any order with --jobs 2); compare by pair.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.count("pair_id") && b.count("pair_id") &&
           std::stoi(a.at("pair_id")) < std::stoi(b.at("pair_id"));
  });
  return rows;
}

double num(const Row& r, const std::string& key) { return std::stod(r.at(key)); }

/// A query CSV of `n` poses (x, y, yaw) from `pose(i)`.
template <class Pose>
void write_queries(const std::string& path, int n, Pose&& pose) {
  std::string q = "x,y,yaw\n";
  char buf[96];
  for (int i = 0; i < n; ++i) {
    const std::array<double, 3> p = pose(i);
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f\n", p[0], p[1], p[2]);
    q += buf;
  }
  test::write_text(path, q);
}

/// `uneven map --query` of `terrain` at the poses of `queries`, with its own cache and output
/// next to the terrain (`tag` tells runs of one file apart), 8 yaws and `sets`; the run's output
/// in `run`, the rows returned.
std::vector<Row> query_map(const std::string& terrain, const std::string& tag,
                           const std::string& queries, const std::string& sets,
                           test::RunResult& run) {
  run = run_uneven("map --terrain " + terrain + " --cache " + terrain + tag + ".map" +
                   " --set mapping.yaw_cells=8 " + sets + " --query " + queries + " --out " +
                   terrain + tag + ".csv");
  EXPECT_EQ(run.status, 0) << run.err;
  return run.status == 0 ? read_rows(terrain + tag + ".csv") : std::vector<Row>{};
}

constexpr double kShiftX = 512345.6, kShiftY = 4123456.4, kShiftZ = 87.0;
const char* const kShift = "512345.6,4123456.4,87";

/// A scenario on `terrain` with the test's mapping settings and the given pairs section.
std::string scenario(const std::string& terrain, const std::string& pairs) {
  // 64 yaw cells: a quarter turn is 16 cells exactly, so a rotated map has the same cells. No
  // voxel grid: its lattice would cut the shifted cloud elsewhere (0.01 m leaves, 0.4 m offset
  // rounding).
  return "name: frames\nterrain: " + terrain +
         "\nmapping: {yaw_cells: 64, voxel_leaf_m: 0}\ntracking: {settle_s: 0.5}\npairs: " + pairs +
         "\n";
}

/// Writes `pairs` transformed: rotated by `angle` about the origin, then shifted.
void write_pairs(const std::string& path, const std::vector<Row>& pairs, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  std::string text = "pair_id,sx,sy,syaw,gx,gy,gyaw\n";
  char buf[256];
  for (const Row& p : pairs) {
    const double sx = num(p, "sx"), sy = num(p, "sy"), gx = num(p, "gx"), gy = num(p, "gy");
    std::snprintf(buf, sizeof buf, "%s,%.6f,%.6f,%.9f,%.6f,%.6f,%.9f\n", p.at("pair_id").c_str(),
                  kShiftX + c * sx - s * sy, kShiftY + s * sx + c * sy,
                  wrap_angle(num(p, "syaw") + angle), kShiftX + c * gx - s * gy,
                  kShiftY + s * gx + c * gy, wrap_angle(num(p, "gyaw") + angle));
    text += buf;
  }
  test::write_text(path, text);
}

/// Same statuses, lengths and curvature; the poses of `b` are those of `a` moved by the frame.
/// The tolerances are the optimiser's, not the frames': the back end stops once its normalised
/// residual is below 1e-3, so its result moves with any perturbation of the input. Measured with
/// Reeds-Shepp curves on this scene: giving the shifted cloud an explicit origin equal to the
/// shift (local coordinates equal to 1e-10 m) still moves mean kappa by up to 0.5 % and durations
/// by 0.2 %; the automatic origin (a fractional offset, so floats round differently, 1e-7 m)
/// by up to 1.4 % and 0.8 %. Lengths agree to 1e-4.
void expect_same_plans(const std::vector<Row>& a, const std::vector<Row>& b, double angle) {
  ASSERT_EQ(a.size(), b.size());
  int ok = 0;
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string id = a[i].at("pair_id");
    ASSERT_EQ(id, b[i].at("pair_id"));
    EXPECT_EQ(a[i].at("status"), b[i].at("status")) << "pair " << id;
    ok += a[i].at("status") == "ok";
    EXPECT_NEAR(num(b[i], "sx"), kShiftX + c * num(a[i], "sx") - s * num(a[i], "sy"), 2e-6);
    EXPECT_NEAR(num(b[i], "gy"), kShiftY + s * num(a[i], "gx") + c * num(a[i], "gy"), 2e-6);
    if (a[i].at("length_m").empty()) continue;
    EXPECT_NEAR(num(b[i], "length_m"), num(a[i], "length_m"), 1e-3 * num(a[i], "length_m"))
        << "pair " << id;
    EXPECT_NEAR(num(b[i], "kappa_mean"), num(a[i], "kappa_mean"), 0.02 * num(a[i], "kappa_mean"))
        << "pair " << id;
    EXPECT_NEAR(num(b[i], "duration_s"), num(a[i], "duration_s"), 0.015 * num(a[i], "duration_s"))
        << "pair " << id;
  }
  EXPECT_GE(ok, static_cast<int>(a.size()) / 2) << "too few ok pairs to compare";
}

TEST(Frames, AShiftedCloudPlansLikeTheOriginalWithPosesInItsOwnFrame) {
  TempDir t;
  ASSERT_EQ(
      run_uneven("scene generate --kind hills --seed 4 --size 7 --out " + t.file("a.pcd")).status,
      0);
  const auto g = run_uneven("scene generate --kind hills --seed 4 --size 7 --origin " +
                            std::string(kShift) + " --out " + t.file("b.pcd"));
  ASSERT_EQ(g.status, 0) << g.err;
  test::write_text(t.file("a.yaml"),
                   scenario("a.pcd", "{random: {count: 8, seed: 3, min_distance_m: 2.0}}"));
  auto r = run_uneven("bench " + t.file("a.yaml") + " --out " + t.file("ra") + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  write_pairs(t.file("pairs_b.csv"), read_rows(t.file("ra/pairs.csv")), 0.0);
  test::write_text(t.file("b.yaml"), scenario("b.pcd", "{file: pairs_b.csv}"));
  r = run_uneven("bench " + t.file("b.yaml") + " --out " + t.file("rb") + " --jobs 2 " +
                 "--save-trajectories");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_plans(read_rows(t.file("ra/runs.csv")), read_rows(t.file("rb/runs.csv")), 0.0);
  // The origin is recorded, and the trajectories are written in the cloud's frame.
  EXPECT_NE(test::read_text(t.file("rb/meta.yaml")).find("origin: [512346, 4123456, 90]"),
            std::string::npos)
      << test::read_text(t.file("rb/meta.yaml"));
  const auto traj = read_rows(t.file("rb/trajectories/v0-pair0.csv"));
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(num(traj[0], "x"), num(read_rows(t.file("pairs_b.csv"))[0], "sx"), 1e-3);
  EXPECT_GT(num(traj[0], "z"), kShiftZ - 1.0);
}

TEST(Frames, AnInvalidEndpointIsNamedInTheCloudsFrame) {
  // A plane too steep to drive anywhere: the start is refused, and the message gives the pose
  // as the user wrote it, not in the map's local frame (as it did before).
  TempDir t;
  ASSERT_EQ(run_uneven("scene generate --kind plane --tilt 0.9 --size 4 --density 300 --origin " +
                       std::string(kShift) + " --out " + t.file("s.pcd"))
                .status,
            0);
  test::write_text(t.file("s.yaml"),
                   scenario("s.pcd", "{list: [{start: [0, 0, 0], goal: [1, 1, 0]}]}"));
  const auto r =
      run_uneven("plan " + t.file("s.yaml") +
                 " --start 512345.2,4123456.7,0 --goal 512346.6,4123456.4,0 --out " + t.file("o"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("invalid_start: start (512345.200, 4123456.700, 0.000) is on "),
            std::string::npos)
      << r.out << r.err;
}

TEST(Frames, ARotatedAndShiftedPlanePlansTheRotatedPaths) {
  // A tree's samples are drawn in the map's own axes, so only paths that need no tree are
  // rotation-invariant: pairs in the middle of a tilted plane, where the shortest curve between
  // them is valid and is the path (frontend.direct_curve).
  TempDir t;
  const std::string gen = "scene generate --kind plane --tilt 0.12 --size 8 --density 300 ";
  ASSERT_EQ(run_uneven(gen + "--out " + t.file("a.pcd")).status, 0);
  ASSERT_EQ(run_uneven(gen + "--origin " + std::string(kShift) +
                       " --rotate 1.5707963267948966 --out " + t.file("c.pcd"))
                .status,
            0);
  test::write_text(t.file("a.yaml"),
                   scenario("a.pcd",
                            "{list: [{start: [-1.5, 0, 0], goal: [1.5, 0.5, 0.3]}, "
                            "{start: [0, -1.5, 1.2], goal: [0.5, 1.5, 1.8]}, "
                            "{start: [1, 1, 3.0], goal: [-1.5, 0.5, 2.5]}, "
                            "{start: [-1, 1.2, -0.8], goal: [1, -1.4, -0.3]}]}"));
  auto r = run_uneven("bench " + t.file("a.yaml") + " --out " + t.file("ra") + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  write_pairs(t.file("pairs_c.csv"), read_rows(t.file("ra/pairs.csv")), kPi / 2);
  test::write_text(t.file("c.yaml"), scenario("c.pcd", "{file: pairs_c.csv}"));
  r = run_uneven("bench " + t.file("c.yaml") + " --out " + t.file("rc") + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = read_rows(t.file("ra/runs.csv"));
  expect_same_plans(a, read_rows(t.file("rc/runs.csv")), kPi / 2);
  for (const Row& row : a) EXPECT_EQ(row.at("status"), "ok") << row.at("message");
}

TEST(Frames, AOneCentimetreStepAtUtmEastingsIsSeenInTheMap) {
  // Flat ground at x = 6e5 with a 1 cm step at x0 + 1: single precision there has a 6 cm grid,
  // so without the local frame the step would vanish or grow to 6 cm.
  TempDir t;
  const double x0 = 600000.0, y0 = 5000000.0;
  std::string text = "x y z\n";
  char buf[128];
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 80; ++j) {
      const double x = x0 + 0.025 * i, y = y0 + 0.025 * j;
      std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f\n", x, y, 250.0 + (x >= x0 + 1.0 ? 0.01 : 0));
      text += buf;
    }
  test::write_text(t.file("step.xyz"), text);
  std::snprintf(buf, sizeof buf, "x,y,yaw\n%.3f,%.3f,0\n%.3f,%.3f,0\n", x0 + 0.5, y0 + 1.0,
                x0 + 1.45, y0 + 1.0);
  test::write_text(t.file("q.csv"), buf);
  // forward_offset 0: the fit is centred on the query point, 0.3 m from the step on each side.
  const auto r = run_uneven("map --terrain " + t.file("step.xyz") + " --cache " + t.file("m.map") +
                            " --set mapping.forward_offset_m=0 --set mapping.yaw_cells=8 " +
                            "--set mapping.voxel_leaf_m=0 --query " + t.file("q.csv") + " --out " +
                            t.file("v.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("origin [600001, 5000001, 250] (auto)"), std::string::npos) << r.out;
  const auto v = read_rows(t.file("v.csv"));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(num(v[0], "z"), 250.0, 1e-4);
  EXPECT_NEAR(num(v[1], "z") - num(v[0], "z"), 0.01, 1e-4);
  EXPECT_EQ(v[0].at("x"), "600000.5");
}

}  // namespace
}  // namespace uneven

namespace uneven {
namespace {

/// `uneven map` on a generated hills cloud of `size_m` metres at `density` points per m^2.
test::RunResult map_of(const TempDir& t, double size_m, double density, const std::string& sets) {
  const std::string cloud = t.file("s" + std::to_string(static_cast<int>(size_m * 10)) + "-" +
                                   std::to_string(static_cast<int>(density)) + ".pcd");
  const auto g =
      run_uneven("scene generate --kind hills --seed 2 --size " + std::to_string(size_m) +
                 " --density " + std::to_string(density) + " --out " + cloud);
  EXPECT_EQ(g.status, 0) << g.err;
  static int maps = 0;  // one cache per call: a shared one would warn that it is stale
  return run_uneven("map --terrain " + cloud + " --cache " +
                    t.file(std::to_string(++maps) + ".map") + " --set mapping.yaw_cells=8 " + sets);
}

TEST(MapExtent, AutoBoundsFollowASmallerOrLargerCloud) {
  TempDir t;
  // Larger than the old fixed 10 m square: all of it is mapped, and nothing warns (at 300
  // points/m^2: at 100 the thin fits would warn).
  auto r = map_of(t, 12.0, 300, "");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("map          [-6, 6] x [-6, 6] m (auto: the cloud's extent)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("240 x 240 x 8"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("[warning]"), std::string::npos) << r.err;
  // The same cloud in a fixed 6 m square: the map covers a quarter of it, and says so.
  r = map_of(t, 12.0, 300, "--set 'mapping.bounds=[-3, 3, -3, 3]'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("the map covers 25% of the cloud's xy extent"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mapping.bounds: auto"), std::string::npos) << r.err;
  // Smaller than a fixed 10 m square: most of the map has no ground, and it says which key.
  r = map_of(t, 4.0, 400, "--set 'mapping.bounds=[-5, 5, -5, 5]'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("coverage     1"), std::string::npos) << r.out;  // about 16 %
  EXPECT_NE(r.err.find("of the map's xy cells have ground"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Set mapping.bounds"), std::string::npos) << r.err;
  // With auto bounds the small cloud is mapped whole.
  r = map_of(t, 4.0, 400, "");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("[-2, 2] x [-2, 2] m (auto"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("[warning]"), std::string::npos) << r.err;
}

TEST(MapExtent, TheCellSharesSumToAHundredPercent) {
  TempDir t;
  const auto r = map_of(t, 4.0, 400, "--set 'mapping.bounds=[-3, 3, -3, 3]'");
  ASSERT_EQ(r.status, 0) << r.err;
  double free = 0, blocked = 0, unknown = 0;
  const auto at = r.out.find("cells free ");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "cells free %lf%%, blocked %lf%%, unknown %lf%%", &free,
                        &blocked, &unknown),
            3)
      << r.out.substr(at, 80);
  EXPECT_GT(unknown, 50.0);  // most of the 6 m square has no cloud under it
  EXPECT_NEAR(free + blocked + unknown, 100.0, 0.15);
}

TEST(Cli, AYawBeyondAFullTurnWarnsThatYawsAreRadians) {
  TempDir t;
  ASSERT_EQ(run_uneven("scene generate --kind plane --size 3 --out " + t.file("p.pcd")).status, 0);
  test::write_text(t.file("s.yaml"), "terrain: p.pcd\nmapping: {yaw_cells: 8}\n");
  const auto r =
      run_uneven("plan " + t.file("s.yaml") + " --start=-1,0,90 --goal=1,0,0 --out " + t.file("o"));
  EXPECT_NE(r.err.find("--start: yaw 90 is more than a full turn: yaws are radians (90 degrees "
                       "would be 1.5708)"),
            std::string::npos)
      << r.err;
}

TEST(MapExtent, ACloudTooThinForThePlaneFitWarnsNamingTheKeys) {
  TempDir t;
  // 30 points/m^2: about 1.9 points in the 0.2 x 0.1 m ellipse, under min_points 3.
  const auto r = map_of(t, 4.0, 30, "");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("points per plane-fit ellipsoid"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mapping.min_points = 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Enlarge mapping.ellipsoid"), std::string::npos) << r.err;
}

TEST(MapExtent, ACloudWhoseThinFitsScatterObstaclesWarnsAndADenseOneDoesNot) {
  TempDir t;
  // 100 points/m^2: 6.3 points per ellipse on average, but about 5 % of the fits hold fewer than
  // three, scattered unknown cells that the occupied policy blocks.
  const auto thin = map_of(t, 4.0, 100, "");
  ASSERT_EQ(thin.status, 0) << thin.err;
  EXPECT_NE(thin.err.find("about 6.3 points per plane-fit ellipsoid"), std::string::npos)
      << thin.err;
  EXPECT_NE(thin.err.find("with mapping.unknown_policy occupied they are obstacles scattered"),
            std::string::npos)
      << thin.err;
  // 400 points/m^2: 25 per ellipse, a short fit once in millions.
  const auto dense = map_of(t, 4.0, 400, "");
  ASSERT_EQ(dense.status, 0) << dense.err;
  EXPECT_EQ(dense.err.find("plane-fit ellipsoid"), std::string::npos) << dense.err;
}

}  // namespace
}  // namespace uneven

namespace uneven {
namespace {

TEST(MapExtent, TwoStoreysWarnAndSayWhichSurfaceIsMapped) {
  TempDir t;
  // A 4 m floor at z = 0 and a deck at z = 1.2 over x, y in [0, 2] (a quarter of the cells),
  // 400 points/m^2 each.
  std::string text;
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 80; ++j) {
      const double x = -2.0 + 0.05 * i, y = -2.0 + 0.05 * j;
      text += std::to_string(x) + " " + std::to_string(y) + " 0\n";
      if (x >= 0.0 && y >= 0.0) text += std::to_string(x) + " " + std::to_string(y) + " 1.2\n";
    }
  test::write_text(t.file("storeys.xyz"), text);
  const std::string map = "map --terrain " + t.file("storeys.xyz") + " --set mapping.yaw_cells=8 ";
  auto r = run_uneven(map + "--cache " + t.file("a.map"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("25.0% of the 0.2 m xy cells with points (100 of 400) hold two or more "
                       "surfaces more than 0.5 m apart"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the lowest at z [0.00, 0.00] m, the highest at z [1.20, 1.20] m, over "
                       "x [0.00, 1.95], y [0.00, 1.95]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("mapping.surface: lowest or highest"), std::string::npos) << r.err;
  r = run_uneven(map + "--cache " + t.file("b.map") + " --set mapping.surface=lowest");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("the lowest surface under each pose (mapping.surface: lowest)"),
            std::string::npos)
      << r.err;
  // A robot taller than the gap between the storeys sees one surface.
  r = run_uneven(map + "--cache " + t.file("c.map") + " --set vehicle.height_m=1.1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("surfaces more than"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace uneven

namespace uneven {
namespace {

TEST(Las, TheMapOfALasCopyIsTheMapOfItsCloudWithinTheQuantum) {
  // The same generated hills in UTM coordinates as PCD (doubles) and LAS (1 mm): 200 poses
  // queried on both maps. Rounding moves each coordinate by at most 0.5 mm, which moves a fit's
  // height by about as much, except where it moves a point across the ellipsoid's boundary (then
  // about 1.5 mm: measured 1.45 mm in z, 0.0036 in the normal, 0.0006 in sigma, 1 traversability
  // flag of 200 at its threshold).
  TempDir t;
  const std::string gen = "scene generate --kind hills --seed 4 --size 6 --density 400 --origin " +
                          std::string(kShift) + " --out ";
  ASSERT_EQ(run_uneven(gen + t.file("a.pcd")).status, 0);
  const auto g = run_uneven(gen + t.file("a.las"));
  ASSERT_EQ(g.status, 0) << g.err;
  write_queries(t.file("q.csv"), 200, [](int i) {
    return std::array<double, 3>{kShiftX - 2.4 + 0.024 * i, kShiftY + 2.4 * std::sin(0.37 * i),
                                 -3.0 + 0.03 * i};
  });
  std::vector<Row> values[2];
  for (int k = 0; k < 2; ++k) {
    test::RunResult r;
    values[k] = query_map(t.file(k == 0 ? "a.pcd" : "a.las"), "", t.file("q.csv"),
                          "--set 'mapping.bounds=[512342.6, 512348.6, 4123453.4, 4123459.4]' "
                          "--set 'mapping.origin=[512345, 4123456, 80]'",
                          r);
    if (k == 1) {
      EXPECT_NE(r.out.find("las 1.4 (point format 6), 14400 points"), std::string::npos) << r.out;
    }
  }
  ASSERT_EQ(values[0].size(), 200u);
  ASSERT_EQ(values[1].size(), 200u);
  int flags_differ = 0;
  double dz_sum = 0.0;
  std::vector<double> dz;
  for (std::size_t i = 0; i < 200; ++i) {
    const Row& a = values[0][i];
    const Row& b = values[1][i];
    dz.push_back(std::abs(num(a, "z") - num(b, "z")));
    dz_sum += dz.back();
    for (const char* key : {"zb_x", "zb_y", "zb_z"}) EXPECT_NEAR(num(a, key), num(b, key), 0.01);
    EXPECT_NEAR(num(a, "sigma"), num(b, "sigma"), 0.002) << i;
    flags_differ += a.at("traversable") != b.at("traversable");
  }
  std::sort(dz.begin(), dz.end());
  std::printf("LAS vs PCD map: |dz| mean %.5f, median %.5f, max %.5f m; flags differ %d / 200\n",
              dz_sum / 200, dz[100], dz.back(), flags_differ);
  EXPECT_LE(dz[100], 0.0005);  // the typical pose: within the rounding of its points
  EXPECT_LE(dz.back(), 0.005);
  EXPECT_LE(flags_differ, 4);
}

}  // namespace
}  // namespace uneven

namespace uneven {
namespace {

TEST(Raster, NorthUpAndRotatedGeoTiffsGiveTheMapsOfTheirClouds) {
  // A tilted plane in UTM 32N, north-up and turned by 0.7 rad about its centre (the geotransform
  // then has rotation terms), each written as a GeoTIFF (a pixel lattice) and as a cloud
  // (jittered points, doubles): the same ground sampled two ways. A plane fit's normal is exact
  // whatever the sampling, so the normals agree to float storage (heights are float32 in the
  // GeoTIFF: 8 um at 87 m); its height is the mean of the points in the ellipsoid (DESIGN.md 2),
  // the plane at their centroid, which the two samplings place up to about 2 cm apart: on this
  // slope of 0.15, 3 mm.
  TempDir t;
  write_queries(t.file("q.csv"), 50, [](int i) {
    return std::array<double, 3>{kShiftX - 2.0 + 0.08 * i, kShiftY + 2.0 * std::cos(0.5 * i),
                                 -3.0 + 0.12 * i};
  });
  for (const char* rotate : {"0", "0.7"}) {
    const std::string gen =
        "scene generate --kind plane --tilt 0.15 --size 8 --density 400 "
        "--origin " +
        std::string(kShift) + " --rotate " + rotate;
    ASSERT_EQ(run_uneven(gen + " --epsg 32632 --out " + t.file("d.tif")).status, 0);
    ASSERT_EQ(run_uneven(gen + " --out " + t.file("c.pcd")).status, 0);
    std::vector<Row> values[2];
    for (int k = 0; k < 2; ++k) {
      test::RunResult r;
      values[k] = query_map(t.file(k == 0 ? "d.tif" : "c.pcd"), rotate, t.file("q.csv"),
                            "--set 'mapping.bounds=[512342.6, 512348.6, 4123453.4, 4123459.4]'", r);
      if (k == 0) {
        EXPECT_NE(r.out.find("crs          WGS 84 / UTM zone 32N (EPSG:32632), metre"),
                  std::string::npos)
            << r.out;
      }
    }
    ASSERT_EQ(values[0].size(), 50u);
    ASSERT_EQ(values[1].size(), 50u);
    for (std::size_t i = 0; i < 50; ++i) {
      EXPECT_NEAR(num(values[0][i], "z"), num(values[1][i], "z"), 0.003) << rotate << " " << i;
      for (const char* key : {"zb_x", "zb_y", "zb_z"})
        EXPECT_NEAR(num(values[0][i], key), num(values[1][i], key), 1e-4) << rotate << " " << i;
      EXPECT_EQ(values[0][i].at("traversable"), values[1][i].at("traversable")) << i;
    }
  }
}

TEST(Raster, ACoarseElevationModelWarnsWithTheEllipsoidThatHoldsEnoughHeights) {
  // A 0.5 m DEM (density 4 per m^2) under the authors' 0.2 x 0.1 m ellipse: at most one height
  // per fit. The warning speaks of pixels, not of a sparse scan, and names an ellipsoid; with it
  // the same raster maps without the warning and with ground in every cell.
  TempDir t;
  const std::string tif = t.file("coarse.tif");
  ASSERT_EQ(run_uneven("scene generate --kind hills --seed 3 --size 12 --density 4 --epsg 32632 "
                       "--out " +
                       tif)
                .status,
            0);
  const auto coarse = run_uneven("map --terrain " + tif + " --cache " + t.file("a.map") +
                                 " --set mapping.yaw_cells=8");
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_NE(coarse.err.find("the raster has one height per 0.5 m pixel"), std::string::npos)
      << coarse.err;
  EXPECT_NE(coarse.err.find("The raster's pixels are too coarse"), std::string::npos) << coarse.err;
  EXPECT_EQ(coarse.err.find("The cloud covers"), std::string::npos) << coarse.err;
  EXPECT_EQ(coarse.err.find("lower mapping.voxel_leaf_m"), std::string::npos) << coarse.err;
  const auto at = coarse.err.find("Set mapping.ellipsoid to at least [");
  ASSERT_NE(at, std::string::npos) << coarse.err;
  double a = 0, b = 0, c = 0;
  ASSERT_EQ(std::sscanf(coarse.err.c_str() + at,
                        "Set mapping.ellipsoid to at least [%lf, %lf, %lf]", &a, &b, &c),
            3);
  EXPECT_NEAR(a, 2.0 * b, 0.002);  // the user's shape, scaled
  EXPECT_EQ(c, 0.1);
  const auto map_with = [&](double k, const std::string& cache) {
    char set[96];
    std::snprintf(set, sizeof set, " --set 'mapping.ellipsoid=[%g, %g, %g]'", k * a, k * b, c);
    return run_uneven("map --terrain " + tif + " --cache " + t.file(cache) +
                      " --set mapping.yaw_cells=8" + set);
  };
  const auto fitted = map_with(1.0, "b.map");
  ASSERT_EQ(fitted.status, 0) << fitted.err;
  EXPECT_EQ(fitted.err.find("height per"), std::string::npos) << fitted.err;
  EXPECT_EQ(fitted.err.find("have ground under a plane fit"), std::string::npos) << fitted.err;
  // Not more than needed: 10 % smaller still leaves fits short.
  const auto smaller = map_with(0.9, "d.map");
  ASSERT_EQ(smaller.status, 0) << smaller.err;
  EXPECT_NE(smaller.err.find("the raster has one height per 0.5 m pixel"), std::string::npos)
      << smaller.err;
  // The same hills at 5 cm: 25 heights per fit, nothing to say.
  const std::string fine = t.file("fine.tif");
  ASSERT_EQ(run_uneven("scene generate --kind hills --seed 3 --size 4 --density 400 --epsg 32632 "
                       "--out " +
                       fine)
                .status,
            0);
  const auto dense = run_uneven("map --terrain " + fine + " --cache " + t.file("c.map") +
                                " --set mapping.yaw_cells=8");
  ASSERT_EQ(dense.status, 0) << dense.err;
  EXPECT_EQ(dense.err.find("[warning]"), std::string::npos) << dense.err;
}

}  // namespace
}  // namespace uneven
