// Conformance with the authors' own mapping values (../shared/fixtures, computed by their code):
// with the reference profile at least 99.5 % of the listed cells must match within 1e-3 in z,
// sigma and both normal components (issue 3).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "test_support.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/builder.hpp"
#include "uneven/mapping/cache.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::mapping {
namespace {

void check_scene(const std::string& cloud_path, const std::string& fixture_path) {
  config::Config c;
  config::apply_file(c, test::source_dir() + "/configs/reference.yaml");
  const terrain::Cloud cloud =
      terrain::preprocess(terrain::load_cloud(cloud_path), c.mapping, cloud_path).cloud;
  const PoseMap map = build_pose_map(cloud.points, c.mapping, 0, false);
  ASSERT_EQ(map.spec().nx, 200);
  ASSERT_EQ(map.spec().nyaw, 64);
  const auto lines = split(test::read_text(fixture_path), '\n');
  int total = 0, ok = 0;
  double worst_z = 0;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const auto f = split(lines[i], ',');
    ASSERT_EQ(f.size(), 7u) << fixture_path << ":" << i + 1;
    const int ix = std::stoi(f[0]), iy = std::stoi(f[1]), k = std::stoi(f[2]);
    const double z = std::stod(f[3]), sigma = std::stod(f[4]), a = std::stod(f[5]),
                 b = std::stod(f[6]);
    const CellValue& v = map.at(ix, iy, k);
    ++total;
    const double dz = std::abs(v.z - z);
    worst_z = std::max(worst_z, dz);
    if (dz <= 1e-3 && std::abs(v.sigma - sigma) <= 1e-3 && std::abs(v.a - a) <= 1e-3 &&
        std::abs(v.b - b) <= 1e-3)
      ++ok;
  }
  ASSERT_GT(total, 1000);
  const double rate = double(ok) / total;
  std::cout << fixture_path << ": " << ok << " / " << total << " cells match (" << 100 * rate
            << " %)\n";
  EXPECT_GE(rate, 0.995);
}

TEST(Conformance, MountainMatchesTheAuthorsMapping) {
  UNEVEN_REQUIRE_SHARED(cloud, "scenes/mountain.pcd");
  UNEVEN_REQUIRE_SHARED(fixture, "fixtures/reference_mapping_mountain.csv");
  check_scene(cloud, fixture);
}

TEST(Conformance, DesertMatchesTheAuthorsMapping) {
  UNEVEN_REQUIRE_SHARED(cloud, "scenes/desert.pcd");
  UNEVEN_REQUIRE_SHARED(fixture, "fixtures/reference_mapping_desert.csv");
  check_scene(cloud, fixture);
}

}  // namespace
}  // namespace uneven::mapping
