// Headers other tools write (issue 35): the one leniency (a point count left to POINTS or to the
// data) and the mismatches that stay errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "terrain/load_error.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {
namespace {

using test::TempDir;
using test::write_text;

std::string expect_error(const std::string& path) { return test_detail::load_error(path); }

/// x y z intensity as 4-byte floats, the layout of the 3D2M-planner clouds.
std::string float_records(int n) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    const float v[4] = {0.5f * static_cast<float>(i), -1.0f * static_cast<float>(i),
                        0.25f + static_cast<float>(i), 7.0f};
    out.append(reinterpret_cast<const char*>(v), sizeof v);
  }
  return out;
}

std::string pcd_header(const std::string& size_lines, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
         "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n" +
         size_lines + "DATA " + data + "\n";
}

TEST(CloudLayout, PcdWithWidthAndHeightZeroReadsPointsRecords) {
  TempDir t;
  const std::string zero = "WIDTH 0\nHEIGHT 0\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\n";
  write_text(t.file("wh0.pcd"), pcd_header(zero, "binary") + float_records(5));
  const WorldCloud c = load_cloud(t.file("wh0.pcd"));
  ASSERT_EQ(c.points.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(c.points[static_cast<std::size_t>(i)].x, 0.5 * i);
    EXPECT_EQ(c.points[static_cast<std::size_t>(i)].y, -1.0 * i);
    EXPECT_EQ(c.points[static_cast<std::size_t>(i)].z, 0.25 + i);
  }
  // No WIDTH line at all, ASCII body of exactly POINTS lines.
  write_text(t.file("nowidth.pcd"), pcd_header("POINTS 2\n", "ascii") + "1 2 3 0\n\n4 5 6 0\n");
  const WorldCloud a = load_cloud(t.file("nowidth.pcd"));
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[1].z, 6.0);
}

TEST(CloudLayout, AsciiPcdLinesPclWouldMisreadAreRefused) {
  // Found by fuzz_cloud: a header line of blanks crashed PCL's parser (SIGSEGV); a body line of
  // blanks, or with too few or too many values, PCL read as a wrong point or skipped.
  TempDir t;
  const std::string size = "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  const std::string body = "1 2 3 0\n4 5 6 0\n";
  for (const std::string lead : {" \n", "\t\n", "\r\n", " FIELDS x\n"}) {
    write_text(t.file("lead.pcd"), lead + pcd_header(size, "ascii") + body);
    EXPECT_NE(expect_error(t.file("lead.pcd")).find("header line 1 begins with a space"),
              std::string::npos)
        << lead;
  }
  write_text(t.file("blank.pcd"), pcd_header(size, "ascii") + "1 2 3 0\n \n4 5 6 0\n");
  EXPECT_NE(
      expect_error(t.file("blank.pcd")).find("data line 2 of the ascii PCD body has 0 values"),
      std::string::npos);
  write_text(t.file("short.pcd"), pcd_header(size, "ascii") + "1 2 3 0\n4 5\n6 0\n");
  EXPECT_NE(expect_error(t.file("short.pcd"))
                .find("data line 2 of the ascii PCD body has 2 values; "
                      "the header declares 4 per point"),
            std::string::npos);
  write_text(t.file("extra.pcd"), pcd_header(size, "ascii") + body + "7 8 9 0\n");
  EXPECT_NE(expect_error(t.file("extra.pcd")).find("has 3 data lines"), std::string::npos);
  // Empty lines and CRLF endings are read as PCL reads them.
  write_text(t.file("crlf.pcd"), pcd_header(size, "ascii") + "1 2 3 0\r\n\n4 5 6 0\r\n");
  const WorldCloud c = load_cloud(t.file("crlf.pcd"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1].x, 4.0);
  EXPECT_EQ(c.points[1].z, 6.0);
}

TEST(CloudLayout, PcdCountMismatchesStayErrors) {
  TempDir t;
  const std::string zero = "WIDTH 0\nHEIGHT 0\nPOINTS 5\n";
  // POINTS larger than the data, and smaller: nothing is guessed.
  write_text(t.file("short.pcd"), pcd_header(zero, "binary") + float_records(4));
  EXPECT_NE(expect_error(t.file("short.pcd")).find("64 bytes"), std::string::npos);
  write_text(t.file("long.pcd"), pcd_header(zero, "binary") + float_records(6));
  EXPECT_NE(expect_error(t.file("long.pcd")).find("overlong"), std::string::npos);
  const std::string line = "1.000 2.000 3.000 0.000\n";
  write_text(t.file("lines.pcd"), pcd_header(zero, "ascii") + line + line);
  EXPECT_NE(expect_error(t.file("lines.pcd")).find("2 data lines"), std::string::npos);
  std::string six;
  for (int i = 0; i < 6; ++i) six += line;
  write_text(t.file("six.pcd"), pcd_header(zero, "ascii") + six);
  EXPECT_NE(expect_error(t.file("six.pcd")).find("6 data lines"), std::string::npos);
  // An ascii body too short for its declared points, whatever the header's form.
  write_text(t.file("tiny.pcd"),
             pcd_header("WIDTH 100000\nHEIGHT 1\nPOINTS 100000\n", "ascii") + line);
  EXPECT_NE(expect_error(t.file("tiny.pcd")).find("too few for the 100000 points"),
            std::string::npos);
  // Both non-zero and different from POINTS.
  write_text(t.file("wh.pcd"),
             pcd_header("WIDTH 2\nHEIGHT 2\nPOINTS 3\n", "binary") + float_records(3));
  EXPECT_NE(expect_error(t.file("wh.pcd")).find("POINTS 3 differs from WIDTH 2 x HEIGHT 2 = 4"),
            std::string::npos);
  // A declared cloud with bytes beyond its records is read as before (PCL pads to pages).
  write_text(t.file("tail.pcd"),
             pcd_header("WIDTH 3\nHEIGHT 1\nPOINTS 3\n", "binary") + float_records(3) + "xx");
  EXPECT_EQ(load_cloud(t.file("tail.pcd")).points.size(), 3u);
  // WIDTH 0 and no POINTS: zero points, as before.
  write_text(t.file("none.pcd"), pcd_header("WIDTH 0\nHEIGHT 0\n", "binary") + float_records(2));
  EXPECT_NE(expect_error(t.file("none.pcd")).find("zero points"), std::string::npos);
}

/// A binary_compressed body of up to 32 bytes as one LZF literal run (control byte = length - 1),
/// fields stored one after another as PCD's compressed layout has them.
std::string compressed_body(const std::vector<float>& field_major) {
  const auto raw = static_cast<std::uint32_t>(field_major.size() * 4);
  const std::uint32_t packed = raw + 1;
  std::string out(reinterpret_cast<const char*>(&packed), 4);
  out.append(reinterpret_cast<const char*>(&raw), 4);
  out.push_back(static_cast<char>(raw - 1));
  out.append(reinterpret_cast<const char*>(field_major.data()), raw);
  return out;
}

TEST(CloudLayout, CompressedPcdWithWidthZero) {
  TempDir t;
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 0\n"
      "POINTS 2\nDATA binary_compressed\n";
  write_text(t.file("c.pcd"), header + compressed_body({1, 2, 3, 4, 5, 6}));
  const WorldCloud c = load_cloud(t.file("c.pcd"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0].x, 1.0);
  EXPECT_EQ(c.points[0].y, 3.0);
  EXPECT_EQ(c.points[1].z, 6.0);
  // An uncompressed size that is not POINTS records stays an error.
  const std::string three =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 0\n"
      "POINTS 3\nDATA binary_compressed\n";
  write_text(t.file("c3.pcd"), three + compressed_body({1, 2, 3, 4, 5, 6}));
  EXPECT_NE(expect_error(t.file("c3.pcd")).find("binary_compressed"), std::string::npos);
}

std::string ply_header(const std::string& format, int vertices) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar c\nend_header\n";
}

std::string ply_records(int n, bool big_endian) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    const float v[3] = {static_cast<float>(i), 2.0f * static_cast<float>(i), -3.5f};
    for (float f : v) {
      char b[4];
      std::memcpy(b, &f, 4);
      if (big_endian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      out.append(b, 4);
    }
    out.push_back('\x09');
  }
  return out;
}

TEST(CloudLayout, PlyVertexZeroCountsItsData) {
  TempDir t;
  for (const bool big : {false, true}) {
    const std::string path = t.file(big ? "be.ply" : "le.ply");
    write_text(path, ply_header(big ? "binary_big_endian" : "binary_little_endian", 0) +
                         ply_records(4, big));
    const WorldCloud c = load_cloud(path);
    ASSERT_EQ(c.points.size(), 4u) << path;
    EXPECT_EQ(c.points[3].x, 3.0) << path;
    EXPECT_EQ(c.points[3].y, 6.0) << path;
    EXPECT_EQ(c.points[3].z, -3.5) << path;
  }
  write_text(t.file("a.ply"), ply_header("ascii", 0) + "1 2 3 0\n4 5 6 0\n");
  const WorldCloud a = load_cloud(t.file("a.ply"));
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[1].y, 5.0);
}

TEST(CloudLayout, PlyCountMismatchesStayErrors) {
  TempDir t;
  // Vertex 0 with a body that is no whole number of 13-byte records.
  write_text(t.file("part.ply"),
             ply_header("binary_little_endian", 0) + ply_records(2, false) + "abc");
  EXPECT_NE(expect_error(t.file("part.ply")).find("no whole number"), std::string::npos);
  // Fewer: truncated, as before.
  write_text(t.file("short.ply"), ply_header("binary_little_endian", 3) + ply_records(2, false));
  EXPECT_NE(expect_error(t.file("short.ply")).find("truncated"), std::string::npos);
  // Header lines PCL's parser would abort on (found by fuzzing): a list in the vertex element,
  // a line PLY does not define.
  write_text(t.file("vlist.ply"),
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nproperty list uchar int idx\nend_header\n0 0 0 1 5\n");
  EXPECT_NE(expect_error(t.file("vlist.ply")).find("the vertex element has a list property"),
            std::string::npos);
  write_text(t.file("mangled.ply"),
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nelem\xd6"
             "ent face 1\nend_header\n0 0 0\n");
  EXPECT_NE(expect_error(t.file("mangled.ply")).find("unknown header line 'elem?ent face 1'"),
            std::string::npos);
  // An ASCII line that does not hold the declared properties.
  write_text(t.file("bad.ply"), ply_header("ascii", 0) + "1 2 3 0\n4 5\n");
  EXPECT_NE(expect_error(t.file("bad.ply")).find("vertex 2"), std::string::npos);
}

}  // namespace
}  // namespace uneven::terrain
