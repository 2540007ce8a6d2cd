#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {
namespace {

using test::TempDir;
using test::write_text;

void expect_load_error(const std::string& path, const std::string& fragment) {
  try {
    load_cloud(path);
    FAIL() << "expected InputError for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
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
      const Cloud back = load_cloud(path, &rep);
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
  const Cloud c = load_cloud(t.file("n.pcd"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[0].z, 3.5f);
  EXPECT_FLOAT_EQ(c.points[1].y, -2.0f);
}

TEST(CloudIo, PlyFacesAreIgnored) {
  TempDir t;
  write_text(
      t.file("m.ply"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0.5\n3 0 1 2\n");
  const Cloud c = load_cloud(t.file("m.ply"));
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_FLOAT_EQ(c.points[2].z, 0.5f);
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
  write_text(t.file("cloud.xyz"), "0 0 0\n");
  expect_load_error(t.file("cloud.xyz"), "unknown terrain format");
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
  const Cloud c = load_cloud(t.file("some.pcd"), &rep);
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(rep.dropped_nonfinite, 1u);
  write_text(t.file("all.pcd"), ascii_pcd("POINTS 2", "nan nan nan\ninf 0 0\n", 2));
  expect_load_error(t.file("all.pcd"), "non-finite");
  write_text(t.file("huge.pcd"), ascii_pcd("POINTS 1", "1e30 0 0\n", 1));
  expect_load_error(t.file("huge.pcd"), "huge");
  write_text(t.file("zero.pcd"), ascii_pcd("POINTS 0", "", 0));
  expect_load_error(t.file("zero.pcd"), "zero points");
}

TEST(Preprocess, CropVoxelAndMapAreaChecks) {
  config::MappingConfig m;
  m.bounds = {-1, 1, -1, 1};
  Cloud c;
  // Four points in one 1 cm voxel, one far away.
  c.points = {{0.001f, 0.001f, 0.0f},
              {0.002f, 0.002f, 0.0f},
              {0.003f, 0.001f, 0.0f},
              {0.004f, 0.004f, 0.0f},
              {50.0f, 50.0f, 0.0f}};
  PreprocessReport rep;
  const Cloud out = preprocess(c, m, "test", &rep);
  EXPECT_EQ(rep.after_voxel, 2u);
  EXPECT_EQ(rep.inside_map, 1u);
  m.crop_box = {-10, 10, -10, 10, -1, 1};
  EXPECT_EQ(preprocess(c, m, "test", &rep).points.size(), 1u);
  // A cloud far outside the map area.
  Cloud far;
  far.points = {{100.0f, 100.0f, 0.0f}, {101.0f, 100.0f, 0.0f}};
  m.crop_box = {-1e4, 1e4, -1e4, 1e4, -1e4, 1e4};
  try {
    preprocess(far, m, "far.pcd", nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no point of the cloud lies inside mapping.bounds"),
              std::string::npos)
        << e.what();
  }
  // A leaf too small for the extent would overflow PCL's voxel index.
  Cloud wide;
  wide.points = {{-5000.0f, -5000.0f, -100.0f}, {5000.0f, 5000.0f, 100.0f}, {0.0f, 0.0f, 0.0f}};
  EXPECT_THROW(preprocess(wide, m, "wide.pcd", nullptr), InputError);
}

}  // namespace
}  // namespace uneven::terrain
