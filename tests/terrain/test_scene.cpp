#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/scene.hpp"

namespace uneven::terrain {
namespace {

TEST(Scene, EveryKindRoundTripsInBothFormats) {
  test::TempDir t;
  for (const auto& name : scene_kind_names()) {
    SceneOptions o;
    o.kind = parse_scene_kind(name);
    o.size_m = 4.0;
    o.density = 100.0;
    o.tilt_rad = 0.2;
    const Cloud c = generate_scene(o);
    ASSERT_EQ(c.points.size(), 1600u) << name;
    for (const std::string ext : {".pcd", ".ply"})
      for (bool ascii : {false, true}) {
        const std::string path = t.file(name + (ascii ? "_a" : "_b") + ext);
        save_cloud(c, path, ascii);
        const WorldCloud back = load_cloud(path);
        ASSERT_EQ(back.points.size(), c.points.size()) << path;
        for (size_t i = 0; i < c.points.size(); ++i) {
          ASSERT_EQ(back.points[i].x, c.points[i].x) << path;
          ASSERT_EQ(back.points[i].z, c.points[i].z) << path;
        }
      }
  }
}

TEST(Scene, SameSeedSameFileDifferentSeedDifferentFile) {
  test::TempDir t;
  SceneOptions o;
  o.kind = SceneKind::kHills;
  o.size_m = 5.0;
  o.density = 50.0;
  save_cloud(generate_scene(o), t.file("a.pcd"), false);
  save_cloud(generate_scene(o), t.file("b.pcd"), false);
  o.seed = 2;
  save_cloud(generate_scene(o), t.file("c.pcd"), false);
  EXPECT_EQ(test::read_text(t.file("a.pcd")), test::read_text(t.file("b.pcd")));
  EXPECT_NE(test::read_text(t.file("a.pcd")), test::read_text(t.file("c.pcd")));
}

TEST(Scene, TheCommittedTerrainsAreRegeneratedByteForByte) {
  // The committed scenes were written before features were looked up in a grid (each point
  // summed every hill): the lookup must drop nothing that shows in a float.
  test::TempDir t;
  const std::pair<const char*, double> scenes[] = {
      {"hills", 10.5}, {"ramps", 6.5}, {"rough", 6.5}, {"crater", 6.5}};
  for (const auto& [name, size] : scenes) {
    SceneOptions o;
    o.kind = parse_scene_kind(name);
    o.size_m = size;
    save_cloud(generate_scene(o), t.file("s.pcd"), false);
    EXPECT_TRUE(test::read_text(t.file("s.pcd")) ==
                test::read_text(test::source_dir() + "/scenes/" + name + ".pcd"))
        << name;
  }
}

TEST(Scene, PlaneHasTheRequestedTilt) {
  SceneOptions o;
  o.kind = SceneKind::kPlane;
  o.tilt_rad = 0.3;
  o.size_m = 2.0;
  o.density = 100.0;
  for (const auto& p : generate_scene(o).points) EXPECT_NEAR(p.z, std::tan(0.3) * p.x, 1e-5);
}

TEST(Scene, KindsDifferAndBadOptionsAreRejected) {
  SceneOptions o;
  o.size_m = 3.0;
  o.density = 20.0;
  o.kind = SceneKind::kCrater;
  const Cloud crater = generate_scene(o);
  o.kind = SceneKind::kHills;
  const Cloud hills = generate_scene(o);
  double diff = 0.0;
  for (size_t i = 0; i < crater.points.size(); ++i)
    diff += std::abs(crater.points[i].z - hills.points[i].z);
  EXPECT_GT(diff, 1.0);
  EXPECT_THROW(parse_scene_kind("moon"), InputError);
  o.size_m = -1.0;
  EXPECT_THROW(generate_scene(o), InputError);
  o.size_m = 1000.0;
  o.density = 1e6;
  EXPECT_THROW(generate_scene(o), InputError);
}

}  // namespace
}  // namespace uneven::terrain
