#pragma once
/// The pose map of a field-scale terrain, computed cell by cell on demand (CONTRACT.md section 12).
///
/// The grid is cut into tiles of `tile_cells` x `tile_cells` xy cells by `tile_yaws` yaw cells. A
/// tile's memory is allocated the first time a query touches it, and each of its cells is fitted
/// the first time it is read, by the same column gather and fit as the full build (so its values
/// are byte-identical to a prebuilt map's), from any thread. A planner touches each xy cell at a
/// few yaws only, so the work follows what it asks, not the map's size.
///
/// Tiles with new cells are saved in a folder next to the full-map caches when they leave memory
/// and when the store is destroyed, and a later run reads them back instead of fitting again. A
/// file holds a chunk of about kChunkCells x kChunkCells xy cells (whole tiles) at every yaw band
/// (a planner touches thousands of small tiles: one file each would be mostly file-system overhead)
/// as a sequence of records, each one tile's computed cells with the map's identity and a checksum,
/// appended with one write under an exclusive flock. A killed run leaves at most a torn last
/// record: a reader stops before it, and the next writer cuts it off before appending (else every
/// later read would meet it mid-file). Other damage is skipped (the reader resumes at the next
/// valid record), so no damaged tile is ever read. Beyond `memory_bytes`
/// the least recently fetched tiles leave memory; those with unsaved cells wait (at most 256 of
/// them, or an eighth of the budget) and are written together, one open and lock per chunk file.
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

constexpr std::uint32_t kTileFormatVersion = 3;
constexpr int kChunkCells = 64;  ///< a chunk file's edge in xy cells (whole tiles)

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
  /// In the store's memory (not left over the budget): threads' handles drop a tile that left,
  /// so that cells are not fitted into a copy the store no longer writes.
  mutable std::atomic<bool> resident{false};
  std::shared_ptr<void> owner;  ///< the memory behind the arrays

  std::size_t local(int ix, int iy, int k) const {
    return (static_cast<std::size_t>(ix - x0) * h + static_cast<std::size_t>(iy - y0)) * d +
           static_cast<std::size_t>(k - k0);
  }
  std::size_t cell_count() const { return static_cast<std::size_t>(w) * h * d; }
  /// The cells' arrays and what holding a tile costs besides (this struct, its control block,
  /// the store's map entry and list node: about 320 bytes).
  std::size_t memory_bytes() const { return cell_count() * (sizeof(CellValue) + 3) + 320; }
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
  std::int64_t tiles_loaded = 0;    ///< tiles read back from the chunk files
  std::int64_t chunks_read = 0;     ///< chunk files read (a chunk is read once, or again for a
                                    ///< tile that left memory)
  std::int64_t tiles_written = 0;
  std::int64_t tiles_evicted = 0;     ///< tiles dropped from memory over the budget
  std::int64_t records_rejected = 0;  ///< torn, damaged or foreign records (cells recomputed)
  std::int64_t write_failures = 0;
  std::int64_t torn_tails_cut = 0;  ///< killed writers' partial records cut off before an append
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

  /// The eight cells of an interpolation, (xs[i], ys[j], ks[k]) in that loop order, computed:
  /// one tile lookup per distinct tile among them (most often one or two). Thread-safe.
  void corners(const int xs[2], const int ys[2], const int ks[2], CellValue out[8]) const;
  /// The nyaw values of one xy cell fitted directly, bypassing the tiles (identical values):
  /// for scattered probes such as drawing pairs. Thread-safe.
  void fit_column(int ix, int iy, CellValue* cells, std::uint8_t* flags) const;

  /// Computes every cell of every tile and writes the files on `jobs` threads, keeping none in
  /// memory, so that later runs only read. Needs a folder.
  void prebuild(int jobs, bool progress) const;

  /// Writes every resident tile with unsaved cells now (also done by the destructor).
  void flush() const;

  TileStats stats() const;

  /// The chunk file holding tile (bx, by, any band).
  std::string chunk_path(int bx, int by) const;

 private:
  struct RecordRef {
    std::uint64_t offset = 0;
    std::uint32_t bytes = 0;
    bool operator<(const RecordRef& o) const { return offset < o.offset; }
    bool operator==(const RecordRef& o) const { return offset == o.offset; }
  };
  using RecordIndex = std::unordered_map<std::int64_t, std::vector<RecordRef>>;
  std::int64_t tile_key(int bx, int by, int band) const {
    return (static_cast<std::int64_t>(bx) * nby_ + by) * nbands_ + band;
  }
  std::int64_t chunk_key(int bx, int by) const {
    return static_cast<std::int64_t>(bx / chunk_tiles_) * (nby_ / chunk_tiles_ + 1) +
           by / chunk_tiles_;
  }
  /// The tile (bx, by, band) from this thread's handles or the store; valid until this
  /// thread's next call.
  const Tile& held(int bx, int by, int band) const;
  std::shared_ptr<Tile> fetch(int bx, int by, int band) const;
  std::shared_ptr<Tile> allocate(int bx, int by, int band) const;
  /// The records of the chunk file of (bx, by), by tile: bad heads and layouts counted and
  /// skipped, checksums left to load_tile (most records of a chunk are never read).
  RecordIndex index_chunk(int bx, int by) const;
  /// Why the record at `rec` (with `available` readable bytes) is not a valid record of chunk
  /// (cbx, cby); empty when it is. Reads nothing beyond `available`. Without `checksum` only its
  /// head and layout are checked (the checksum is then checked when the tile is read).
  std::string check_record(const unsigned char* rec, std::size_t available, int cbx, int cby,
                           bool checksum = true) const;
  /// A chunk file open for reading, closed when the last holder lets go.
  struct OpenFile {
    int fd = -1;
    OpenFile() = default;
    OpenFile(const OpenFile&) = delete;
    OpenFile& operator=(const OpenFile&) = delete;
    ~OpenFile();
  };
  /// The chunk file of tile (bx, by) from the recently opened ones (a field run reads millions
  /// of tiles from a few thousand files: an open and a close per tile read cost more than the
  /// read), or null when it does not exist. Appends of any process are seen (same file).
  std::shared_ptr<const OpenFile> open_for_reading(int bx, int by) const;
  static constexpr std::size_t kOpenFiles = 64;
  /// The tile built from its records (read again and checked), or null when none is valid.
  std::shared_ptr<Tile> load_tile(int bx, int by, int band,
                                  const std::vector<RecordRef>& refs) const;
  void compute_cell(const Tile& t, int ix, int iy, int k, std::size_t i) const;
  /// Counts `n` bad records of the chunk file `path`; the run's first is logged with `problem`.
  void count_rejected(std::int64_t n, const std::string& path, const std::string& problem) const;
  /// Cuts a killed writer's partial last record off the chunk file `fd` (locked exclusively),
  /// walking the record heads from where this process last knew the file to be whole.
  void cut_torn_tail(int fd, std::int64_t chunk) const;
  /// The record of the tile's computed cells (empty when it has none); clears its dirty flag.
  std::vector<unsigned char> make_record(const Tile& t) const;
  /// Appends the tiles' computed cells to their chunk files, one open, lock and cut per file;
  /// returns how many records were written. Nothing without a folder.
  std::size_t write(std::vector<std::shared_ptr<Tile>> tiles) const;
  /// Inserts a fetched tile (mutex_ held) and returns the tiles that leave memory.
  std::vector<std::shared_ptr<Tile>> insert(std::int64_t key, std::shared_ptr<Tile> tile) const;
  /// Makes `tile` resident under `lock` (held; it may be released meanwhile), queues the dirty
  /// tiles that leave for writing and writes a batch when enough wait; returns `tile`.
  std::shared_ptr<Tile> admit(std::int64_t key, std::shared_ptr<Tile> tile,
                              std::unique_lock<std::mutex>& lock) const;
  /// Drops the written tiles from pending_ (mutex_ held), unless they have new cells again.
  void forget_written(const std::vector<std::shared_ptr<Tile>>& written) const;
  static constexpr std::size_t kWriteBatch = 256;  ///< most tiles waiting before a batch is written

  GridSpec spec_;
  TileOptions options_;
  int nbx_ = 0, nby_ = 0, nbands_ = 0;
  int chunk_tiles_ = 1;       // a chunk's edge in tiles
  std::uint64_t serial_ = 0;  // tells this store's thread-local handles from others'
  std::unique_ptr<PointIndex> index_;
  std::unique_ptr<PlaneFitter> fitter_;
  struct BlockPool;
  std::shared_ptr<BlockPool> pool_;  // shared with the tiles' deleters: tiles can outlive the store

  mutable std::mutex mutex_;
  mutable std::condition_variable ready_;
  struct Slot {
    std::shared_ptr<Tile> tile;  // null while another thread reads it
    std::list<std::int64_t>::iterator lru;
  };
  mutable std::unordered_map<std::int64_t, Slot> tiles_;
  struct Chunk {
    enum State { kUnread, kReading, kRead } state = kUnread;
    std::unordered_map<std::int64_t, std::vector<RecordRef>> records;  // valid ones, by tile
  };
  mutable std::unordered_map<std::int64_t, Chunk> chunks_;
  mutable std::mutex append_;  // one appending writer at a time in this process
  mutable std::unordered_map<std::int64_t, std::uint64_t> whole_end_;  // by chunk, under append_
  mutable std::list<std::int64_t> lru_;  // most recently fetched first
  // Tiles that left memory with unsaved cells, by key, until a batch writes them (a fetch
  // meanwhile takes one back); batch_writing_ while a thread writes a batch.
  mutable std::unordered_map<std::int64_t, std::shared_ptr<Tile>> pending_;
  mutable bool batch_writing_ = false;
  mutable std::mutex files_mutex_;  // guards the two below
  mutable std::list<std::pair<std::int64_t, std::shared_ptr<const OpenFile>>> file_lru_;
  mutable std::unordered_map<std::int64_t, decltype(file_lru_)::iterator> open_files_;
  std::size_t write_batch_ = kWriteBatch;  // pending_ size that starts a batch
  mutable TileStats stats_;
  mutable std::atomic<std::int64_t> cells_computed_{0};
  mutable std::atomic<bool> warned_write_{false};
};

}  // namespace uneven::mapping
