#pragma once
/// The pose map of a field-scale terrain, computed cell by cell on demand (CONTRACT.md section 12).
///
/// The grid is cut into tiles of `tile_cells` x `tile_cells` xy cells by `tile_yaws` yaw cells. A
/// tile's memory is allocated the first time a query touches it, and each of its cells is fitted
/// the first time it is read, by the same column gather and fit as the full build (so its values
/// are byte-identical to a prebuilt map's), from any thread. A planner touches each xy cell at a
/// few yaws only, so the work follows what it asks, not the map's size.
///
/// Tiles are written to a folder next to the full-map caches when they are dropped from memory
/// and when the store is destroyed, one file each (identity, checksum, which cells are computed;
/// written to a temporary file and renamed, so a killed run never leaves a damaged tile), and a
/// later run reads them back instead of fitting again. Beyond `memory_bytes` the least recently
/// fetched tiles leave memory.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"
#include "uneven/mapping/pose_map.hpp"

namespace uneven::mapping {

class PointIndex;
class PlaneFitter;

constexpr std::uint32_t kTileFormatVersion = 2;

/// One tile: a block of xy cells by a band of yaw cells, with a state per cell.
struct Tile {
  int bx = 0, by = 0, band = 0;  ///< tile coordinates
  int x0 = 0, y0 = 0, k0 = 0;    ///< first cell
  int w = 0, h = 0, d = 0;       ///< cells along x, y and yaw (edge tiles are smaller)
  CellValue* cells = nullptr;
  std::uint8_t* flags = nullptr;
  std::uint8_t* occupancy = nullptr;           ///< 1 = blocked under the map's limits
  std::atomic<std::uint8_t>* state = nullptr;  ///< 0 not computed, 1 computed, 2 being computed
  mutable std::atomic<bool> dirty{false};      ///< cells computed since it was read or written
  std::shared_ptr<void> owner;                 ///< the memory behind the arrays

  std::size_t local(int ix, int iy, int k) const {
    return (static_cast<std::size_t>(ix - x0) * h + static_cast<std::size_t>(iy - y0)) * d +
           static_cast<std::size_t>(k - k0);
  }
  std::size_t cell_count() const { return static_cast<std::size_t>(w) * h * d; }
  std::size_t memory_bytes() const { return cell_count() * (sizeof(CellValue) + 3); }
};

struct TileOptions {
  int tile_cells = 8;            ///< tile edge in xy cells
  int tile_yaws = 3;             ///< yaw cells per tile
  std::size_t memory_bytes = 0;  ///< tiles kept in memory; 0 = no limit
  std::string folder;            ///< where tile files go; empty = memory only
  std::uint64_t identity = 0;    ///< the map's cache identity hash, checked in every tile file
  /// Whether a fitted cell is blocked under the map's limits (its occupancy).
  std::function<bool(const CellValue&, std::uint8_t flag)> blocked;
};

/// Counters since construction (for reports and tests).
struct TileStats {
  std::int64_t cells_computed = 0;  ///< cells fitted from the cloud
  std::int64_t tiles_created = 0;   ///< tiles allocated empty (no file)
  std::int64_t tiles_loaded = 0;    ///< tiles read back from their files
  std::int64_t tiles_written = 0;
  std::int64_t tiles_evicted = 0;   ///< tiles dropped from memory over the budget
  std::int64_t tiles_rejected = 0;  ///< files found damaged or of other inputs (recomputed)
  std::int64_t write_failures = 0;
  std::size_t resident_bytes = 0;
  std::size_t peak_resident_bytes = 0;
};

class TileStore {
 public:
  /// `points` in the local frame (preprocessed); `spec` the whole map's grid.
  TileStore(const std::vector<Point3>& points, const GridSpec& spec, const config::MappingConfig& m,
            TileOptions options);
  /// Writes the tiles with cells computed since they were read.
  ~TileStore();
  TileStore(const TileStore&) = delete;
  TileStore& operator=(const TileStore&) = delete;

  const GridSpec& spec() const { return spec_; }
  const TileOptions& options() const { return options_; }
  int tiles_x() const { return nbx_; }
  int tiles_y() const { return nby_; }
  int yaw_bands() const { return nbands_; }

  /// The tile holding cell (ix, iy, k), with that cell computed; `i` receives the cell's index
  /// in it. Thread-safe. The reference stays valid until this thread's next call.
  const Tile& cell_at(int ix, int iy, int k, std::size_t& i) const;

  /// The nyaw values of one xy cell fitted directly, bypassing the tiles (identical values):
  /// for scattered probes such as drawing pairs. Thread-safe.
  void fit_column(int ix, int iy, CellValue* cells, std::uint8_t* flags) const;

  /// Computes every cell of every tile and writes the files on `jobs` threads, keeping none in
  /// memory, so that later runs only read. Needs a folder.
  void prebuild(int jobs, bool progress) const;

  /// Writes every resident tile with unsaved cells now (also done by the destructor).
  void flush() const;

  TileStats stats() const;

  /// The file of tile (bx, by, band).
  std::string tile_path(int bx, int by, int band) const;

 private:
  std::shared_ptr<Tile> fetch(int bx, int by, int band) const;
  std::shared_ptr<Tile> allocate(int bx, int by, int band) const;
  std::shared_ptr<Tile> load(int bx, int by, int band) const;
  void compute_cell(const Tile& t, int ix, int iy, int k, std::size_t i) const;
  void write(const Tile& t) const;

  GridSpec spec_;
  config::MappingConfig m_;
  TileOptions options_;
  int nbx_ = 0, nby_ = 0, nbands_ = 0;
  std::uint64_t serial_ = 0;  // tells this store's thread-local handles from others'
  std::unique_ptr<PointIndex> index_;
  std::unique_ptr<PlaneFitter> fitter_;

  mutable std::mutex mutex_;
  mutable std::condition_variable ready_;
  struct Slot {
    std::shared_ptr<Tile> tile;  // null while another thread loads it
    std::list<std::int64_t>::iterator lru;
  };
  mutable std::unordered_map<std::int64_t, Slot> tiles_;
  mutable std::list<std::int64_t> lru_;  // most recently fetched first
  mutable TileStats stats_;
  mutable std::atomic<std::int64_t> cells_computed_{0};
  mutable std::atomic<bool> warned_write_{false};
};

}  // namespace uneven::mapping
