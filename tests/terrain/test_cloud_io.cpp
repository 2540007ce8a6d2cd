#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "terrain/load_error.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {
namespace {

using test::TempDir;
using test::write_text;

void expect_load_error(const std::string& path, const std::string& fragment) {
  const std::string msg = test_detail::load_error(path);
  EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
}

Cloud small_cloud() {
  Cloud c;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      c.points.push_back({0.1f * i - 0.45f, 0.1f * j - 0.45f, 0.01f * (i + j)});
  return c;
}

std::string ascii_pcd(const std::string& points_line, const std::string& body, int n) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n" + points_line +
         "\nDATA ascii\n" + body;
}

TEST(CloudIo, RoundTripsAllFormats) {
  TempDir t;
  const Cloud c = small_cloud();
  for (const std::string name : {"a.pcd", "b.ply"}) {
    for (bool ascii : {false, true}) {
      const std::string path = t.file((ascii ? "ascii_" : "bin_") + name);
      save_cloud(c, path, ascii);
      LoadReport rep;
      const WorldCloud back = load_cloud(path, &rep);
      ASSERT_EQ(back.points.size(), c.points.size()) << path;
      EXPECT_NE(rep.format.find(ascii ? "ascii" : "binary"), std::string::npos) << rep.format;
      for (size_t i = 0; i < c.points.size(); ++i) {
        EXPECT_EQ(back.points[i].x, c.points[i].x) << path;
        EXPECT_EQ(back.points[i].y, c.points[i].y) << path;
        EXPECT_EQ(back.points[i].z, c.points[i].z) << path;
      }
    }
  }
}

TEST(CloudIo, ReadsExtraFieldsAndDoubles) {
  TempDir t;
  write_text(
      t.file("n.pcd"),
      "VERSION 0.7\nFIELDS x y z normal_x intensity\nSIZE 8 8 8 4 4\nTYPE F F F F F\n"
      "COUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1.5 2.5 3.5 0 9\n-1 -2 -3 0 9\n");
  const WorldCloud c = load_cloud(t.file("n.pcd"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.points[0].z, 3.5);
  EXPECT_DOUBLE_EQ(c.points[1].y, -2.0);
}

TEST(CloudIo, PlyFacesAreIgnored) {
  TempDir t;
  write_text(
      t.file("m.ply"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0.5\n3 0 1 2\n");
  const WorldCloud c = load_cloud(t.file("m.ply"));
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_DOUBLE_EQ(c.points[2].z, 0.5);
}

TEST(CloudIo, RejectsMissingEmptyGarbageAndUnknown) {
  TempDir t;
  expect_load_error(t.file("missing.pcd"), "not found");
  write_text(t.file("empty.pcd"), "");
  expect_load_error(t.file("empty.pcd"), "empty");
  write_text(t.file("garbage.pcd"), "this is not a point cloud\n\x01\x02\x03");
  expect_load_error(t.file("garbage.pcd"), "not a valid PCD");
  write_text(t.file("garbage.ply"), "hello\nworld\n");
  expect_load_error(t.file("garbage.ply"), "not a valid PLY");
  write_text(t.file("cloud.las"), "0 0 0\n");
  expect_load_error(t.file("cloud.las"), "not a valid LAS file");
  write_text(t.file("cloud.e57"), "0 0 0\n");
  expect_load_error(t.file("cloud.e57"), "unknown terrain format");
  std::filesystem::create_directory(t.file("dir.pcd"));
  expect_load_error(t.file("dir.pcd"), "not a regular file");
}

TEST(CloudIo, RejectsTruncatedFiles) {
  TempDir t;
  const Cloud c = small_cloud();
  for (const std::string name : {"t.pcd", "t.ply"}) {
    const std::string path = t.file(name);
    save_cloud(c, path, false);
    const std::string full = test::read_text(path);
    write_text(path, full.substr(0, full.size() - 200));
    expect_load_error(path, "truncated");
  }
  write_text(t.file("short.pcd"), ascii_pcd("POINTS 3", "0 0 0\n1 1 1\n", 3));
  expect_load_error(t.file("short.pcd"), "PCD");
}

TEST(CloudIo, NonFinitePointsAreDroppedOrRefused) {
  TempDir t;
  write_text(t.file("some.pcd"), ascii_pcd("POINTS 3", "0 0 0\nnan 1 1\n2 2 2\n", 3));
  LoadReport rep;
  const WorldCloud c = load_cloud(t.file("some.pcd"), &rep);
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(rep.dropped_nonfinite, 1u);
  write_text(t.file("all.pcd"), ascii_pcd("POINTS 2", "nan nan nan\ninf 0 0\n", 2));
  expect_load_error(t.file("all.pcd"), "non-finite");
  write_text(t.file("huge.pcd"), ascii_pcd("POINTS 1", "1e30 0 0\n", 1));
  expect_load_error(t.file("huge.pcd"), "huge");
  write_text(t.file("zero.pcd"), ascii_pcd("POINTS 0", "", 0));
  expect_load_error(t.file("zero.pcd"), "zero points");
}

WorldCloud world_cloud(const std::vector<WorldPoint>& points) {
  WorldCloud c;
  c.points = points;
  return c;
}

TEST(Preprocess, CropVoxelAndMapAreaChecks) {
  config::MappingConfig m;
  m.bounds = {-1, 1, -1, 1};
  m.origin = {0, 0, 0};
  // Four points in one 1 cm voxel, one far away.
  const WorldCloud c = world_cloud({{0.001, 0.001, 0.0},
                                    {0.002, 0.002, 0.0},
                                    {0.003, 0.001, 0.0},
                                    {0.004, 0.004, 0.0},
                                    {50.0, 50.0, 0.0}});
  PreprocessReport rep;
  // The automatic crop box follows the bounds (plus a plane fit's reach): the far point goes.
  const PreparedCloud out = preprocess(c, m, "test", &rep);
  EXPECT_EQ(rep.after_crop, 4u);
  EXPECT_EQ(rep.after_voxel, 1u);
  EXPECT_TRUE(out.frame.crop_auto);
  EXPECT_NEAR(out.frame.crop_box[1], 1.0 + config::plane_fit_reach(m), 1e-12);
  EXPECT_TRUE(std::isinf(out.frame.crop_box[5]));
  m.crop_box = {-1e4, 1e4, -1e4, 1e4, -1e4, 1e4};
  preprocess(c, m, "test", &rep);
  EXPECT_EQ(rep.after_voxel, 2u);
  EXPECT_EQ(rep.inside_map, 1u);
  m.crop_box = {-10, 10, -10, 10, -1, 1};
  EXPECT_EQ(preprocess(c, m, "test", &rep).cloud.points.size(), 1u);
  // A cloud far outside the map area: the message names the cloud's extent.
  const WorldCloud far = world_cloud({{100.0, 100.0, 0.0}, {101.0, 100.0, 0.0}});
  m.crop_box = {-1e4, 1e4, -1e4, 1e4, -1e4, 1e4};
  try {
    preprocess(far, m, "far.pcd", nullptr);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no point of the cloud lies inside mapping.bounds"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("the cloud spans x [100, 101], y [100, 100]"), std::string::npos) << msg;
  }
  m.crop_box.reset();
  try {
    preprocess(far, m, "far.pcd", nullptr);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("lies inside mapping.crop_box"), std::string::npos) << msg;
    EXPECT_NE(msg.find("x [100, 101]"), std::string::npos) << msg;
  }
  // A leaf too small for the xy extent would overflow PCL's voxel index: the cloud is filtered
  // in blocks of whole voxels, with the centroids of one pass (here, 1e12 voxels: the two
  // points near the origin share a voxel, the far ones keep theirs).
  m.crop_box = {-1e4, 1e4, -1e4, 1e4, -1e4, 1e4};
  const WorldCloud wide = world_cloud({{-5000.0, -5000.0, -100.0},
                                       {5000.0, 5000.0, 100.0},
                                       {0.0012, 0.0014, 0.0},
                                       {0.0016, 0.0018, 0.0}});
  const PreparedCloud filtered = preprocess(wide, m, "wide.pcd", &rep);
  ASSERT_EQ(filtered.cloud.points.size(), 3u);
  int near_origin = 0;
  for (const Point3& p : filtered.cloud.points)
    if (std::abs(p.x) < 1.0) {
      ++near_origin;
      EXPECT_NEAR(p.x, 0.0014, 1e-6);
      EXPECT_NEAR(p.y, 0.0016, 1e-6);
    }
  EXPECT_EQ(near_origin, 1);
  // A z extent alone beyond the index is still refused, naming the leaf and the extent.
  m.crop_box = {-1e4, 1e4, -1e4, 1e4, -1e8, 1e8};
  const WorldCloud tall = world_cloud({{0.0, 0.0, -2e7}, {0.5, 0.5, 2e7}, {0.0, 0.0, 0.0}});
  try {
    preprocess(tall, m, "tall.pcd", nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mapping.voxel_leaf_m = 0.01 is too small"),
              std::string::npos)
        << e.what();
  }
}

TEST(Preprocess, AutoBoundsFollowTheCloudOnWholeCells) {
  config::MappingConfig m;  // bounds, crop box and origin auto
  m.voxel_leaf_m = 0.0;     // keeps the point order
  const WorldCloud c = world_cloud({{-3.21, -1.02, 0.5}, {7.77, 4.4, 1.5}, {0.0, 0.0, 1.0}});
  PreprocessReport rep;
  const PreparedCloud out = preprocess(c, m, "c.pcd", &rep);
  const TerrainFrame& f = out.frame;
  EXPECT_TRUE(f.bounds_auto && f.origin_auto && f.crop_auto);
  EXPECT_NEAR(f.bounds[0], -3.25, 1e-9);
  EXPECT_NEAR(f.bounds[1], 7.80, 1e-9);
  EXPECT_NEAR(f.bounds[2], -1.05, 1e-9);
  EXPECT_NEAR(f.bounds[3], 4.40, 1e-9);
  // Centre of the xy extent rounded to 1 m; heights near 0 stay as they are (z to 10 m).
  EXPECT_EQ(f.origin[0], 2.0);
  EXPECT_EQ(f.origin[1], 2.0);
  EXPECT_EQ(f.origin[2], 0.0);
  EXPECT_EQ(rep.inside_map, 3u);
  EXPECT_NEAR(out.cloud.points[1].x, 7.77f - 2.0f, 1e-6);
}

TEST(Preprocess, AutoBoundsRefuseAMapTooLargeNamingTheExtent) {
  config::MappingConfig m;
  const WorldCloud c = world_cloud({{0.0, 0.0, 0.0}, {2000.0, 2000.0, 1.0}});
  try {
    preprocess(c, m, "big.pcd", nullptr);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("big.pcd"), std::string::npos) << msg;
    EXPECT_NE(msg.find("x [0, 2000], y [0, 2000]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mapping.bounds"), std::string::npos) << msg;
  }
}

TEST(Preprocess, UtmCoordinatesKeepMillimetresInTheLocalFrame) {
  // A 1 cm step at x = 6e5: in single precision at that magnitude the grid is 6 cm, the step
  // would vanish; subtracting the origin in double keeps it exact to the micrometre.
  config::MappingConfig m;
  m.voxel_leaf_m = 0.0;
  const double x0 = 600000.0, y0 = 5000000.0;
  const WorldCloud c = world_cloud({{x0 + 0.123, y0 + 0.456, 100.0},
                                    {x0 + 0.133, y0 + 0.456, 100.01},
                                    {x0 + 2.0, y0 + 2.0, 100.0}});
  const PreparedCloud out = preprocess(c, m, "utm.pcd", nullptr);
  EXPECT_EQ(out.frame.origin[0], x0 + 1.0);
  EXPECT_EQ(out.frame.origin[1], y0 + 1.0);
  EXPECT_EQ(out.frame.origin[2], 100.0);
  const auto& p = out.cloud.points;
  EXPECT_NEAR(p[1].x - p[0].x, 0.010, 1e-6);
  EXPECT_NEAR(p[1].z - p[0].z, 0.010, 1e-6);
  EXPECT_NEAR(p[0].y, -0.544, 1e-6);
}

TEST(CloudIo, ReadsTextPointLists) {
  TempDir t;
  write_text(t.file("a.xyz"), "# exported\n600000.125 5000000.5 12.25\n600001 5000001 12.5 7 8\n");
  EXPECT_THROW(load_cloud(t.file("a.xyz")), InputError);  // 3 then 5 fields
  write_text(t.file("b.xyz"), "# exported\n600000.125 5000000.5 12.25\n600001\t5000001  12.5\n");
  LoadReport rep;
  const WorldCloud b = load_cloud(t.file("b.xyz"), &rep);
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_DOUBLE_EQ(b.points[0].x, 600000.125);
  EXPECT_DOUBLE_EQ(b.points[1].y, 5000001.0);
  EXPECT_EQ(rep.extent.hi[2], 12.5);
  // A comma-separated file with a header naming the columns in another order.
  write_text(t.file("c.csv"), "intensity,Z,X,Y\n5,1.5,10.25,20.5\n6,2.5,11,21\n");
  const WorldCloud c = load_cloud(t.file("c.csv"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.points[0].x, 10.25);
  EXPECT_DOUBLE_EQ(c.points[0].y, 20.5);
  EXPECT_DOUBLE_EQ(c.points[0].z, 1.5);
  // NaN points are dropped like in binary clouds; bad lines name the file and line.
  write_text(t.file("d.txt"), "0 0 0\nnan 1 1\n2 2 2\n");
  LoadReport drep;
  EXPECT_EQ(load_cloud(t.file("d.txt"), &drep).points.size(), 2u);
  EXPECT_EQ(drep.dropped_nonfinite, 1u);
  write_text(t.file("e.txt"), "0 0 0\n1 1 x\n");
  expect_load_error(t.file("e.txt"), "e.txt:2: expected numbers");
  write_text(t.file("f.txt"), "a b c\n1 2 3\n");
  expect_load_error(t.file("f.txt"), "names no x, y and z columns");
  write_text(t.file("g.txt"), "# only a comment\n");
  expect_load_error(t.file("g.txt"), "zero points");
}

TEST(CloudIo, WorldCloudsRoundTripInDoublePrecision) {
  TempDir t;
  const WorldCloud c =
      world_cloud({{612345.678901, 4123456.123456, 87.000123}, {612346.5, 4123457.25, 88.5}});
  for (const std::string name : {"w.pcd", "w.ply"})
    for (bool ascii : {false, true}) {
      const std::string path = t.file((ascii ? "a_" : "b_") + name);
      save_cloud(c, path, ascii);
      const WorldCloud back = load_cloud(path);
      ASSERT_EQ(back.points.size(), 2u) << path;
      for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(back.points[i].x, c.points[i].x) << path;
        EXPECT_EQ(back.points[i].y, c.points[i].y) << path;
        EXPECT_EQ(back.points[i].z, c.points[i].z) << path;
      }
    }
  // A folder that does not exist is named in the error.
  try {
    save_cloud(c, t.file("no/dir/x.pcd"), false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uneven::terrain
