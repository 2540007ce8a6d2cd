#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "map_fixtures.hpp"
#include "test_support.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/error.hpp"
#include "uneven/mapping/cache.hpp"

namespace uneven::mapping {
namespace {

struct Fixture {
  std::vector<Point3> points;
  config::Config config;
  PoseMap map;
  CacheIdentity identity;
};

Fixture make_fixture() {
  Fixture f;
  f.points =
      test::sample_surface([](double x, double y) { return 0.1 * x + 0.05 * y * y; }, 1.2, 0.03);
  f.config.mapping = test::small_grid();
  f.config.mapping.yaw_cells = 8;
  f.map = build_pose_map(f.points, f.config.mapping, 0, false);
  f.identity = make_identity(f.points, f.config.mapping, frame_of(f.config.mapping));
  return f;
}

void flip_byte(const std::string& path, std::streamoff offset) {
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(offset);
  char c = 0;
  io.read(&c, 1);
  c ^= 0x20;
  io.seekp(offset);
  io.write(&c, 1);
}

TEST(Cache, RoundTripIsExact) {
  test::TempDir t;
  const Fixture f = make_fixture();
  write_cache(t.file("m.map"), f.map, f.identity);
  const CacheRead r = read_cache(t.file("m.map"), f.identity);
  ASSERT_EQ(r.status, CacheStatus::kValid) << r.message;
  ASSERT_EQ(r.map.cells().size(), f.map.cells().size());
  EXPECT_EQ(0, std::memcmp(r.map.cells().data(), f.map.cells().data(),
                           f.map.cells().size() * sizeof(CellValue)));
  EXPECT_EQ(0, std::memcmp(r.map.flags().data(), f.map.flags().data(), f.map.flags().size()));
  EXPECT_EQ(r.map.spec().nyaw, 8);
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(t.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(Cache, StaleParametersAndOtherCloudAreNamed) {
  test::TempDir t;
  const Fixture f = make_fixture();
  write_cache(t.file("m.map"), f.map, f.identity);
  config::Config other = f.config;
  other.mapping.iterations = 3;
  CacheRead r =
      read_cache(t.file("m.map"), make_identity(f.points, other.mapping, frame_of(other.mapping)));
  EXPECT_EQ(r.status, CacheStatus::kStale);
  EXPECT_NE(r.message.find("mapping.iterations was 2, now 3"), std::string::npos) << r.message;
  auto moved = f.points;
  moved[10].z += 0.01f;
  r = read_cache(t.file("m.map"),
                 make_identity(moved, f.config.mapping, frame_of(f.config.mapping)));
  EXPECT_EQ(r.status, CacheStatus::kStale);
  EXPECT_NE(r.message.find("cloud_hash"), std::string::npos) << r.message;
  // The unknown policy and limits are applied at query time: not part of the identity.
  other = f.config;
  other.mapping.unknown_policy = config::UnknownPolicy::kFree;
  other.limits.c_min = 0.9;
  EXPECT_EQ(
      read_cache(t.file("m.map"), make_identity(f.points, other.mapping, frame_of(other.mapping)))
          .status,
      CacheStatus::kValid);
}

TEST(Cache, TruncationFlippedBytesAndVersionAreDetected) {
  test::TempDir t;
  const Fixture f = make_fixture();
  const std::string path = t.file("m.map");
  write_cache(path, f.map, f.identity);
  const std::string full = test::read_text(path);

  test::write_text(path, full.substr(0, full.size() / 2));
  CacheRead r = read_cache(path, f.identity);
  EXPECT_EQ(r.status, CacheStatus::kCorrupt);
  EXPECT_NE(r.message.find("truncated"), std::string::npos) << r.message;

  test::write_text(path, full);
  flip_byte(path, static_cast<std::streamoff>(full.size() - 5000));  // in the cells
  r = read_cache(path, f.identity);
  EXPECT_EQ(r.status, CacheStatus::kCorrupt);
  EXPECT_NE(r.message.find("checksum"), std::string::npos) << r.message;

  test::write_text(path, full);
  flip_byte(path, 20);  // in the header text
  EXPECT_EQ(read_cache(path, f.identity).status, CacheStatus::kCorrupt);

  std::string old = full;
  old[8] = 0;  // version 0 (little-endian u32 after the magic)
  test::write_text(path, old);
  r = read_cache(path, f.identity);
  EXPECT_EQ(r.status, CacheStatus::kVersion);
  EXPECT_NE(r.message.find("version 0"), std::string::npos) << r.message;

  test::write_text(path, "not a cache at all");
  EXPECT_EQ(read_cache(path, f.identity).status, CacheStatus::kCorrupt);
  EXPECT_EQ(read_cache(t.file("absent.map"), f.identity).status, CacheStatus::kMissing);
}

TEST(Cache, ConcurrentWritersLeaveOneValidCache) {
  test::TempDir t;
  const Fixture f = make_fixture();
  std::vector<std::thread> writers;
  for (int i = 0; i < 4; ++i)
    writers.emplace_back([&] { write_cache(t.file("m.map"), f.map, f.identity); });
  for (auto& w : writers) w.join();
  EXPECT_EQ(read_cache(t.file("m.map"), f.identity).status, CacheStatus::kValid);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(t.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(Cache, ObtainRebuildsStaleCachesUnlessForbidden) {
  test::TempDir t;
  terrain::Cloud cloud;
  cloud.points = test::sample_surface([](double x, double) { return 0.2 * x; }, 1.2, 0.03);
  terrain::save_cloud(cloud, t.file("t.pcd"), false);
  config::Config c;
  c.mapping = test::small_grid();
  c.mapping.yaw_cells = 8;
  ObtainOptions o;
  o.cache_path = t.file("m.map");
  o.progress = false;
  ObtainReport rep;
  obtain_map(t.file("t.pcd"), c.mapping, o, &rep);
  EXPECT_TRUE(rep.built);
  obtain_map(t.file("t.pcd"), c.mapping, o, &rep);
  EXPECT_FALSE(rep.built);
  c.mapping.iterations = 3;
  o.no_rebuild = true;
  try {
    obtain_map(t.file("t.pcd"), c.mapping, o, &rep);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mapping.iterations"), std::string::npos) << e.what();
  }
  o.no_rebuild = false;
  obtain_map(t.file("t.pcd"), c.mapping, o, &rep);
  EXPECT_TRUE(rep.built);
  obtain_map(t.file("t.pcd"), c.mapping, o, &rep);
  EXPECT_FALSE(rep.built);
}

TEST(Cache, ListCleanAndTheSizeCapGoByLastUse) {
  test::TempDir t;
  const Fixture f = make_fixture();
  namespace fs = std::filesystem;
  const auto now = fs::file_time_type::clock::now();
  const char* names[] = {"old.map", "mid.map", "new.map"};
  for (int i = 0; i < 3; ++i) {
    write_cache(t.file(names[i]), f.map, f.identity);
    fs::last_write_time(t.file(names[i]), now - std::chrono::hours(24 * (10 - 4 * i)));
  }
  test::write_text(t.file("notes.txt"), "not a cache");
  const auto caches = list_caches(t.path());
  ASSERT_EQ(caches.size(), 3u);
  EXPECT_EQ(fs::path(caches[0].path).filename(), "old.map");  // least recently used first
  EXPECT_NEAR(caches[0].age_days, 10.0, 0.01);
  EXPECT_NE(caches[0].summary.find("40 x 40 x 8 cells"), std::string::npos) << caches[0].summary;
  // A cap of two caches removes the least recently used one, never the one kept.
  const std::uintmax_t one = caches[0].bytes;
  auto removed = enforce_cache_cap(t.path(), 2 * one, t.file("old.map"));
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(fs::path(removed[0].path).filename(), "mid.map");
  EXPECT_TRUE(fs::exists(t.file("old.map")));
  // Clean by age, then everything; other files stay.
  removed = clean_caches(t.path(), 5.0, false);
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(fs::path(removed[0].path).filename(), "old.map");
  EXPECT_EQ(clean_caches(t.path(), 0.0, true).size(), 1u);
  EXPECT_TRUE(list_caches(t.path()).empty());
  EXPECT_TRUE(fs::exists(t.file("notes.txt")));
}

}  // namespace
}  // namespace uneven::mapping
