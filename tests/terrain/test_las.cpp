// LAS 1.2-1.4 (issue 34): round trips at the scale's quantum in UTM coordinates, the class filter,
// records longer than their format, and every malformed header refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "../../src/terrain/las_io.hpp"
#include "terrain/load_error.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {
namespace {

using test::TempDir;

WorldCloud utm_cloud() {
  WorldCloud c;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 20; ++j)
      c.points.push_back({612000.0 + 0.0731 * i + 1e-7 * j, 4123000.0 + 0.0457 * j,
                          87.0 + 0.3 * std::sin(0.2 * i) - 0.0001 * j});
  return c;
}

using test_detail::load_error;

TEST(Las, RoundTripsEveryVersionWithinTheQuantum) {
  TempDir t;
  const WorldCloud c = utm_cloud();
  const std::pair<int, int> kinds[] = {{2, 0}, {2, 3}, {3, 1}, {3, 5}, {4, 6}, {4, 10}};
  for (const auto& [minor, format] : kinds) {
    const std::string path =
        t.file("v" + std::to_string(minor) + "f" + std::to_string(format) + ".las");
    las::WriteOptions o;
    o.minor_version = minor;
    o.point_format = format;
    las::write(c, path, o);
    LoadReport rep;
    const WorldCloud back = load_cloud(path, &rep);
    ASSERT_EQ(back.points.size(), c.points.size()) << path;
    EXPECT_EQ(rep.format,
              "las 1." + std::to_string(minor) + " (point format " + std::to_string(format) + ")");
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      EXPECT_NEAR(back.points[i].x, c.points[i].x, 0.0005 + 1e-9) << path << " " << i;
      EXPECT_NEAR(back.points[i].y, c.points[i].y, 0.0005 + 1e-9) << path << " " << i;
      EXPECT_NEAR(back.points[i].z, c.points[i].z, 0.0005 + 1e-9) << path << " " << i;
    }
  }
}

TEST(Las, ItsPointsAreThoseOfAPcdWrittenFromIt) {
  // The reader's doubles (X * scale + offset) survive a double-precision PCD bit for bit, so a map
  // of the LAS file is the map of that PCD.
  TempDir t;
  las::write(utm_cloud(), t.file("a.las"), las::WriteOptions{});
  const WorldCloud a = load_cloud(t.file("a.las"));
  save_cloud(a, t.file("a.pcd"), false);
  const WorldCloud b = load_cloud(t.file("a.pcd"));
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].x, b.points[i].x);
    EXPECT_EQ(a.points[i].y, b.points[i].y);
    EXPECT_EQ(a.points[i].z, b.points[i].z);
  }
}

/// The bytes of a file, and back.
std::string bytes_of(const std::string& path) { return test::read_text(path); }

TEST(Las, TheClassFilterKeepsTheListedClasses) {
  TempDir t;
  const WorldCloud c = utm_cloud();
  for (const int format : {1, 7}) {
    const std::string path = t.file("c" + std::to_string(format) + ".las");
    las::WriteOptions o;
    o.minor_version = 4;
    o.point_format = format;
    las::write(c, path, o);
    // Every third point becomes vegetation (5); formats 0-5 keep flags in the class byte's high
    // bits, which must not change the class.
    std::string b = bytes_of(path);
    const std::size_t at = format < 6 ? 15 : 16, len = format < 6 ? 28 : 36;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      char& cls = b[375 + i * len + at];
      cls = static_cast<char>(i % 3 == 0 ? 5 : (format < 6 ? 0xE2 : 2));
    }
    test::write_text(path, b);
    LoadOptions ground;
    ground.las_classes = {2};
    EXPECT_EQ(load_cloud(path, nullptr, ground).points.size(), 400u) << path;
    LoadOptions both;
    both.las_classes = {5, 2};
    EXPECT_EQ(load_cloud(path, nullptr, both).points.size(), 600u) << path;
    LoadOptions none;
    none.las_classes = {6};
    EXPECT_NE(load_error(path, none)
                  .find("none of its 600 points has a class in "
                        "mapping.las_classes [6]"),
              std::string::npos);
  }
}

TEST(Las, RecordsLongerThanTheirFormatAreSkippedByTheirLength) {
  TempDir t;
  const WorldCloud c = utm_cloud();
  las::WriteOptions o;  // 1.4, format 6: 30-byte records
  las::write(c, t.file("a.las"), o);
  const std::string a = bytes_of(t.file("a.las"));
  std::string b = a.substr(0, 375);
  const std::uint16_t longer = 34;
  std::memcpy(&b[105], &longer, 2);
  for (std::size_t i = 0; i < c.points.size(); ++i) b += a.substr(375 + 30 * i, 30) + "XTRA";
  test::write_text(t.file("b.las"), b);
  const WorldCloud x = load_cloud(t.file("a.las")), y = load_cloud(t.file("b.las"));
  ASSERT_EQ(y.points.size(), x.points.size());
  for (std::size_t i = 0; i < x.points.size(); ++i) {
    EXPECT_EQ(y.points[i].x, x.points[i].x);
    EXPECT_EQ(y.points[i].z, x.points[i].z);
  }
}

TEST(Las, MalformedFilesAreRefusedNamingTheField) {
  TempDir t;
  const WorldCloud c = utm_cloud();
  las::write(c, t.file("ok.las"), las::WriteOptions{});
  const std::string ok = bytes_of(t.file("ok.las"));
  auto variant = [&](const std::string& name, const std::string& bytes) {
    test::write_text(t.file(name), bytes);
    return load_error(t.file(name));
  };
  auto patched = [&](std::size_t offset, const void* v, std::size_t n) {
    std::string b = ok;
    std::memcpy(&b[offset], v, n);
    return b;
  };
  EXPECT_NE(variant("short.las", ok.substr(0, 200)).find("fewer than the 227"), std::string::npos);
  EXPECT_NE(variant("sig.las", "LASX" + ok.substr(4)).find("'LASF' signature"), std::string::npos);
  const unsigned char v11 = 1;
  EXPECT_NE(variant("v11.las", patched(25, &v11, 1)).find("version 1.1"), std::string::npos);
  const std::uint64_t many = 601;
  EXPECT_NE(variant("count.las", patched(247, &many, 8)).find("truncated LAS file: 601 point"),
            std::string::npos);
  const std::uint16_t shorter = 29;
  EXPECT_NE(variant("len.las", patched(105, &shorter, 2))
                .find("point record length 29, shorter than the 30 bytes of format 6"),
            std::string::npos);
  const unsigned char laz = 6 | 0x80;
  EXPECT_NE(variant("laz.las", patched(104, &laz, 1)).find("laszip"), std::string::npos);
  const unsigned char eleven = 11;
  EXPECT_NE(variant("fmt.las", patched(104, &eleven, 1)).find("record format 11"),
            std::string::npos);
  const std::uint32_t beyond = 1u << 30;
  EXPECT_NE(variant("off.las", patched(96, &beyond, 4)).find("offset to point data"),
            std::string::npos);
  const double zero = 0.0;
  EXPECT_NE(variant("scale.las", patched(139, &zero, 8)).find("Y scale factor"), std::string::npos);
  const std::uint64_t none = 0;
  EXPECT_NE(variant("zero.las", patched(247, &none, 8)).find("zero points"), std::string::npos);
  test::write_text(t.file("x.laz"), ok);
  EXPECT_NE(load_error(t.file("x.laz")).find("pdal translate"), std::string::npos);
}

}  // namespace
}  // namespace uneven::terrain
