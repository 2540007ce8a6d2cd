// The tiled pose map (mapping/tiles.hpp): the same values as the full build, whatever the order,
// the threads, the memory budget and the state of the tile files.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <thread>

#include "map_fixtures.hpp"
#include "test_support.hpp"
#include "uneven/core/random.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/mapping/tiles.hpp"

namespace uneven::mapping {
namespace {

namespace fs = std::filesystem;

/// A terrain with slopes, a 4 cm step and a hole (unknown cells), over [-1, 1]^2 at 16 yaws.
struct Terrain {
  std::vector<Point3> points;
  config::MappingConfig mapping;
  config::LimitsConfig limits;
  GridSpec spec;

  Terrain()
      : Terrain([](double x, double y) {
          return 0.2 * std::sin(2.1 * x) * std::cos(1.7 * y) + (x > 0.3 ? 0.04 : 0.0);
        }) {}
  explicit Terrain(const std::function<double(double, double)>& surface) {
    auto all = test::sample_surface(surface, 1.3, 0.02, 7);
    for (const Point3& p : all)
      if (std::hypot(p.x + 0.4, p.y - 0.3) > 0.35) points.push_back(p);
    mapping = test::small_grid();
    limits.c_min = 0.9;  // some slopes blocked
    spec = GridSpec::from_config(mapping);
  }

  TerrainMap full() const {
    return TerrainMap(build_pose_map(points, spec, mapping, 1, false), limits,
                      mapping.unknown_policy);
  }
  TerrainMap tiled(const std::string& folder, std::size_t memory_bytes = 0,
                   std::uint64_t identity = 42) const {
    TiledSource src;
    src.points = points;
    src.spec = spec;
    src.mapping = mapping;
    src.options.tile_cells = 8;  // 5 x 5 xy blocks
    src.options.tile_yaws = 3;   // 6 bands, the last of one yaw cell
    src.options.memory_bytes = memory_bytes;
    src.options.folder = folder;
    src.options.identity = identity;
    return TerrainMap(std::move(src), limits, mapping.unknown_policy);
  }
};

/// Every cell of `cells` (indices into the grid) compared with the full map, on `threads`
/// threads that each visit them in their own order. Returns the number of differences.
int compare_cells(const TerrainMap& full, const TerrainMap& tiled, std::vector<std::int64_t> cells,
                  int threads) {
  const GridSpec& g = full.spec();
  std::atomic<int> differences{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t, order = cells]() mutable {
      Rng rng(100 + t);
      for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.index(i)]);
      for (const std::int64_t c : order) {
        const int k = static_cast<int>(c % g.nyaw);
        const int iy = static_cast<int>(c / g.nyaw % g.ny);
        const int ix = static_cast<int>(c / g.nyaw / g.ny);
        const CellValue a = full.cell(ix, iy, k), b = tiled.cell(ix, iy, k);
        if (std::memcmp(&a, &b, sizeof a) != 0 || full.flag(ix, iy, k) != tiled.flag(ix, iy, k) ||
            full.cell_traversable(ix, iy, k) != tiled.cell_traversable(ix, iy, k))
          ++differences;
      }
    });
  for (auto& th : pool) th.join();
  return differences.load();
}

std::vector<std::int64_t> all_cells(const GridSpec& g) {
  std::vector<std::int64_t> v(static_cast<std::size_t>(g.cell_count()));
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(TiledMap, ValuesAreThoseOfTheFullBuildFromSeveralThreads) {
  const Terrain t;
  const TerrainMap full = t.full();
  const TerrainMap tiled = t.tiled("");
  ASSERT_NE(tiled.tiles(), nullptr);
  ASSERT_EQ(tiled.tiles()->tiles_x(), 5);
  ASSERT_EQ(tiled.tiles()->yaw_bands(), 6);
  // The terrain has all three kinds of cell, so the comparison covers each.
  const auto fr = full.fractions();
  ASSERT_GT(fr.unknown, 0.01);
  ASSERT_GT(fr.blocked, 0.01);
  ASSERT_GT(fr.free, 0.3);
  EXPECT_EQ(compare_cells(full, tiled, all_cells(t.spec), 4), 0);
  // Each cell fitted once although four threads read every one.
  EXPECT_EQ(tiled.tiles()->stats().cells_computed, t.spec.cell_count());
  // Interpolated queries and column rules agree too.
  Rng rng(3);
  int differences = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = rng.uniform(-1.0, 1.0), y = rng.uniform(-1.0, 1.0);
    const double yaw = rng.uniform(-kPi, kPi);
    TerrainSample a, b;
    ASSERT_TRUE(full.sample(x, y, yaw, a));
    ASSERT_TRUE(tiled.sample(x, y, yaw, b));
    differences +=
        a.z != b.z || a.sigma != b.sigma || a.d_a != b.d_a || a.sin_vphi_x != b.sin_vphi_x;
    differences += full.can_stand(x, y, yaw) != tiled.can_stand(x, y, yaw);
    differences += full.traversable_any_yaw(x, y) != tiled.traversable_any_yaw(x, y);
  }
  EXPECT_EQ(differences, 0);
}

TEST(TiledMap, ACellIsFittedOnlyWhenRead) {
  const Terrain t;
  const TerrainMap tiled = t.tiled("");
  tiled.cell(3, 4, 3);
  tiled.cell(3, 4, 5);
  tiled.cell(30, 20, 15);
  const TileStats st = tiled.tiles()->stats();
  EXPECT_EQ(st.cells_computed, 3);
  EXPECT_EQ(st.tiles_created, 2);  // (3, 4) at yaws 3 and 5 share a tile (band 1)
}

TEST(TiledMap, SavedTilesAreReadBackAndDamagedRecordsSkipped) {
  test::TempDir dir;
  const std::string folder = dir.file("tiles");
  const Terrain t;
  const TerrainMap full = t.full();
  const GridSpec& g = t.spec;
  std::vector<std::int64_t> half;
  for (std::int64_t c = 0; c < g.cell_count(); ++c)  // every other yaw, alternating by column
    if ((c % g.nyaw + c / g.nyaw) % 2 == 0) half.push_back(c);
  {
    const TerrainMap first = t.tiled(folder);
    ASSERT_EQ(compare_cells(full, first, half, 2), 0);
    EXPECT_EQ(first.tiles()->stats().tiles_written, 0);  // saved when the map goes
  }
  // 5 x 5 blocks of 8 xy cells fit in one chunk of kChunkCells^2 cells: one file, one record
  // per tile.
  const std::string chunk = folder + "/0_0.chunk";
  ASSERT_TRUE(fs::exists(chunk));
  ASSERT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator{}), 1);
  const auto one_pass_bytes = fs::file_size(chunk);

  {
    const TerrainMap second = t.tiled(folder);
    EXPECT_EQ(compare_cells(full, second, half, 2), 0);
    const TileStats st = second.tiles()->stats();
    EXPECT_EQ(st.cells_computed, 0);
    EXPECT_EQ(st.tiles_loaded, 150);
    EXPECT_EQ(st.chunks_read, 1);
    EXPECT_EQ(st.records_rejected, 0);
    // The other half is fitted on top of what was read, and saved with it (appended).
    EXPECT_EQ(compare_cells(full, second, all_cells(g), 1), 0);
    EXPECT_EQ(second.tiles()->stats().cells_computed, g.cell_count() - std::int64_t(half.size()));
  }
  EXPECT_GT(fs::file_size(chunk), 2 * one_pass_bytes);

  // A flipped byte in a record of the first pass, and a torn record (a killed writer) followed
  // by a later run's record: both bad records are skipped, the reader resumes at the next
  // record, and the values are the same (the flipped record's tile has a complete record from
  // the second pass). A torn record at the very end is an append in progress: not an error.
  {
    std::string bytes = test::read_text(chunk);
    std::uint32_t first_bytes = 0;
    std::memcpy(&first_bytes, bytes.data() + 4, 4);
    const std::string first_record = bytes.substr(0, first_bytes);
    std::fstream io(chunk, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(200);
    io.put('\x5a');
    io.seekp(0, std::ios::end);
    io.write("UTR3\x40\x00\x00\x00partial", 15);
    io.write(first_record.data(), static_cast<std::streamsize>(first_record.size()));
    io.write("UTR3\xff\x00\x00\x00", 8);
  }
  {
    const TerrainMap third = t.tiled(folder);
    EXPECT_EQ(compare_cells(full, third, all_cells(g), 2), 0);
    const TileStats st = third.tiles()->stats();
    EXPECT_EQ(st.records_rejected, 2);
    EXPECT_EQ(st.tiles_loaded, 150);
    EXPECT_EQ(st.cells_computed, 0);
  }
  // Records of another map are never read.
  {
    const TerrainMap other = t.tiled(folder, 0, /*identity=*/43);
    EXPECT_EQ(compare_cells(full, other, half, 1), 0);
    EXPECT_EQ(other.tiles()->stats().tiles_loaded, 0);
    EXPECT_GE(other.tiles()->stats().records_rejected, 300);
  }
}

/// Whether the chunk file is a sequence of whole records, walked by their heads' sizes.
bool whole_records_only(const std::string& chunk) {
  const std::string bytes = test::read_text(chunk);
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::uint32_t bytes_of_record = 0;
    if (bytes.size() - pos < 56 || bytes.compare(pos, 4, "UTR3") != 0) return false;
    std::memcpy(&bytes_of_record, bytes.data() + pos + 4, 4);
    if (bytes_of_record < 64 || bytes_of_record > bytes.size() - pos) return false;
    pos += bytes_of_record;
  }
  return true;
}

TEST(TiledMap, AKilledWritersPartialRecordIsCutBeforeTheNextAppend) {
  // Three runs each fit a third of the cells. After the first and the second, a killed writer's
  // last write is simulated: a prefix of a record, shorter than a record head, then longer.
  // Each next run cuts it off before it appends, so the file stays whole records and no later
  // reader meets damage in the middle of it.
  test::TempDir dir;
  const std::string folder = dir.file("tiles");
  const std::string chunk = folder + "/0_0.chunk";
  const Terrain t;
  const TerrainMap full = t.full();
  const GridSpec& g = t.spec;
  std::vector<std::int64_t> thirds[3];
  for (std::int64_t c = 0; c < g.cell_count(); ++c)
    thirds[(c % g.nyaw + c / g.nyaw) % 3].push_back(c);
  std::string first_record;
  for (int run = 0; run < 3; ++run) {
    const TerrainMap tiled = t.tiled(folder);
    EXPECT_EQ(compare_cells(full, tiled, thirds[run], 2), 0) << "run " << run;
    tiled.tiles()->flush();
    const TileStats st = tiled.tiles()->stats();
    EXPECT_EQ(st.records_rejected, 0) << "run " << run;
    EXPECT_EQ(st.torn_tails_cut, run == 0 ? 0 : 1) << "run " << run;
    EXPECT_TRUE(whole_records_only(chunk)) << "run " << run;
    if (run == 0) {
      const std::string bytes = test::read_text(chunk);
      std::uint32_t n = 0;
      std::memcpy(&n, bytes.data() + 4, 4);
      first_record = bytes.substr(0, n);
      ASSERT_GT(first_record.size(), 1000u);
    }
    if (run < 2) {
      std::ofstream out(chunk, std::ios::app | std::ios::binary);
      out << first_record.substr(0, run == 0 ? 20 : 1000);
    }
  }
  const TerrainMap last = t.tiled(folder);
  EXPECT_EQ(compare_cells(full, last, all_cells(g), 2), 0);
  EXPECT_EQ(last.tiles()->stats().cells_computed, 0);
  EXPECT_EQ(last.tiles()->stats().records_rejected, 0);
}

TEST(TiledMap, AChunkFileOfGarbageIsReadSafely) {
  // Random bytes, with record heads planted that claim sizes beyond the file or cells that do
  // not fit: every one is rejected without reading past the data (ASan in CI), and the values are
  // fitted as if there were no file.
  test::TempDir dir;
  const Terrain t;
  const TerrainMap full = t.full();
  fs::create_directories(dir.file("tiles"));
  std::string junk(20000, '\0');
  Rng rng(11);
  for (char& c : junk) c = static_cast<char>(rng.index(256));
  for (std::size_t at : {0u, 700u, 5000u, 19990u}) {
    std::memcpy(&junk[at], "UTR3", 4);
    const std::uint32_t bytes = at == 0 ? 100 : (at == 700 ? 4000000000u : 64);
    std::memcpy(&junk[at + 4], &bytes, 4);
  }
  test::write_text(dir.file("tiles/0_0.chunk"), junk);
  const TerrainMap tiled = t.tiled(dir.file("tiles"));
  EXPECT_EQ(compare_cells(full, tiled, all_cells(t.spec), 2), 0);
  EXPECT_GE(tiled.tiles()->stats().records_rejected, 1);
  EXPECT_EQ(tiled.tiles()->stats().tiles_loaded, 0);
}

TEST(TiledMap, ATinyMemoryBudgetEvictsAndKeepsTheValues) {
  test::TempDir dir;
  const Terrain t;
  const TerrainMap full = t.full();
  // About three tiles' worth: most fetches evict.
  const std::size_t tile_bytes = 8 * 8 * 3 * (sizeof(CellValue) + 3) + 320;
  const std::size_t budget = 3 * tile_bytes;
  // Every third cell: nearly every read fetches a tile, and a tile that left memory is fetched
  // again from its file rather than used from a thread's handle.
  std::vector<std::int64_t> third;
  for (std::int64_t c = 0; c < t.spec.cell_count(); c += 3) third.push_back(c);
  const TerrainMap tiled = t.tiled(dir.file("tiles"), budget);
  EXPECT_EQ(compare_cells(full, tiled, third, 2), 0);
  const TileStats st = tiled.tiles()->stats();
  EXPECT_GT(st.tiles_evicted, 100);
  EXPECT_LE(st.peak_resident_bytes, budget + tile_bytes);
  EXPECT_GT(st.tiles_loaded, 0);  // evicted tiles come back from their files
  // Without a folder, evicted cells are simply computed again, and nothing is written anywhere
  // (a folder-less store once appended its evicted tiles to files in "/").
  const TerrainMap memory_only = t.tiled("", budget);
  EXPECT_EQ(compare_cells(full, memory_only, all_cells(t.spec), 2), 0);
  EXPECT_GT(memory_only.tiles()->stats().cells_computed, t.spec.cell_count());
  EXPECT_EQ(memory_only.tiles()->stats().tiles_written, 0);
  EXPECT_EQ(memory_only.tiles()->stats().write_failures, 0);
}

TEST(TiledMap, TilesLeavingMemoryAreWrittenInBatchesAndNoCellIsLost) {
  // A budget of 100 tiles: evicted tiles with new cells wait in batches of 12 (an eighth of the
  // budget); some are fetched back while they wait. Every fitted cell still reaches the file:
  // the next run fits none.
  test::TempDir dir;
  const std::string folder = dir.file("tiles");
  const Terrain t;
  const TerrainMap full = t.full();
  const std::size_t tile_bytes = 8 * 8 * 3 * (sizeof(CellValue) + 3) + 320;
  {
    const TerrainMap tiled = t.tiled(folder, 100 * tile_bytes);
    EXPECT_EQ(compare_cells(full, tiled, all_cells(t.spec), 1), 0);
    const TileStats st = tiled.tiles()->stats();
    EXPECT_GT(st.tiles_evicted, 100);
    EXPECT_GT(st.tiles_written, 0);  // batches written while the run goes on
    EXPECT_EQ(st.write_failures, 0);
  }
  const TerrainMap again = t.tiled(folder);
  EXPECT_EQ(compare_cells(full, again, all_cells(t.spec), 2), 0);
  EXPECT_EQ(again.tiles()->stats().cells_computed, 0);
  EXPECT_EQ(again.tiles()->stats().records_rejected, 0);
}

TEST(TiledMap, AClosedPocketIsWhatTheRegionsOfTheWholeGridSay) {
  // Without a cap the local flood is the region test: a pocket is proven exactly when the whole
  // grid's region labels differ, on the whole grid and on tiles alike (same cell count).
  // Two steep rings close pockets on gentle slopes (with the usual hole of unknown ground).
  const Terrain t([](double x, double y) {
    const double r1 = std::hypot(x - 0.4, y + 0.3), r2 = std::hypot(x + 0.5, y + 0.6);
    return 0.05 * std::sin(2.1 * x) + 0.6 * std::exp(-std::pow((r1 - 0.35) / 0.1, 2)) +
           0.6 * std::exp(-std::pow((r2 - 0.3) / 0.1, 2));
  });
  const TerrainMap full = t.full();
  const TerrainMap tiled = t.tiled("");
  const std::int64_t all = t.spec.cell_count();
  Rng rng(5);
  int apart = 0, together = 0;
  for (int n = 0; n < 300; ++n) {
    const double x0 = rng.uniform(-1, 1), y0 = rng.uniform(-1, 1);
    const double x1 = rng.uniform(-1, 1), y1 = rng.uniform(-1, 1);
    const int r0 = full.region(x0, y0), r1 = full.region(x1, y1);
    if (r0 < 0) continue;  // blocked at every yaw: check_endpoints says so first
    if (r1 < 0) continue;
    const Pocket p = closed_pocket(full, x0, y0, x1, y1, all);
    EXPECT_EQ(p.point >= 0, r0 != r1) << x0 << " " << y0 << " -> " << x1 << " " << y1;
    const Pocket on_tiles = closed_pocket(tiled, x0, y0, x1, y1, all);
    EXPECT_EQ(on_tiles.point, p.point);
    EXPECT_EQ(on_tiles.cells, p.cells);
    (r0 != r1 ? apart : together)++;
    if (p.point < 0) continue;
    // The smaller region is the one found, and its size is its cell count in the labels.
    std::int64_t sizes[2] = {0, 0};
    for (int ix = 0; ix < t.spec.nx; ++ix)
      for (int iy = 0; iy < t.spec.ny; ++iy) {
        const int r = full.region(t.spec.x_center(ix), t.spec.y_center(iy));
        sizes[0] += r == r0;
        sizes[1] += r == r1;
      }
    EXPECT_EQ(p.cells, sizes[p.point]);
    EXPECT_LE(p.cells, sizes[1 - p.point]);
    // A cap below the pocket's size proves nothing.
    EXPECT_EQ(closed_pocket(tiled, x0, y0, x1, y1, std::min(sizes[0], sizes[1]) - 1).point, -1);
  }
  EXPECT_GT(apart, 10);  // the terrain has separate regions, and connected pairs too
  EXPECT_GT(together, 10);
}

TEST(TiledMap, PrebuildWritesEveryCell) {
  test::TempDir dir;
  const Terrain t;
  const TerrainMap full = t.full();
  {
    const TerrainMap tiled = t.tiled(dir.file("tiles"));
    tiled.tiles()->prebuild(2, false);
    EXPECT_EQ(tiled.tiles()->stats().cells_computed, t.spec.cell_count());
    EXPECT_EQ(tiled.tiles()->stats().tiles_written, 150);
    EXPECT_EQ(tiled.tiles()->stats().records_rejected, 0);
  }
  const TerrainMap again = t.tiled(dir.file("tiles"));
  EXPECT_EQ(compare_cells(full, again, all_cells(t.spec), 2), 0);
  EXPECT_EQ(again.tiles()->stats().cells_computed, 0);
}

TEST(TiledMap, FractionsAreEstimatedFromSampledColumns) {
  const Terrain t;
  const auto exact = t.full().fractions();
  const auto estimate = t.tiled("").fractions();
  EXPECT_EQ(exact.sampled_columns, 0);
  EXPECT_EQ(estimate.sampled_columns, 40 * 40);  // a small map: every column
  EXPECT_NEAR(estimate.unknown, exact.unknown, 1e-12);
  EXPECT_NEAR(estimate.ground_columns, exact.ground_columns, 1e-12);
  EXPECT_NEAR(estimate.free_columns, exact.free_columns, 1e-12);
}

}  // namespace
}  // namespace uneven::mapping
