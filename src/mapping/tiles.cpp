// The tile store in memory (mapping/tiles.hpp): the block pool, the tiles held and their
// eviction, fetching and fitting cells on demand, prebuilding. The chunk files are tile_files.cpp.
#include "uneven/mapping/tiles.hpp"

#include <sys/mman.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <random>
#include <thread>

#include "uneven/core/cpus.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/hash.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/progress.hpp"
#include "uneven/mapping/builder.hpp"
#include "uneven/mapping/plane_fit.hpp"
#include "uneven/mapping/point_index.hpp"

namespace fs = std::filesystem;

namespace uneven::mapping {
namespace {

static_assert(sizeof(std::atomic<std::uint8_t>) == 1 &&
                  std::atomic<std::uint8_t>::is_always_lock_free,
              "cell states are single lock-free bytes");

std::atomic<std::uint64_t> g_next_serial{1};

/// A thread's recent tiles: most reads hit here and take no lock. Each entry keeps its tile
/// alive, so a tile the store drops is freed once no thread holds it. 1024 entries (4 MB of
/// tiles held at most per thread) cover the tiles along a 100 m path, which one evaluation of
/// the back end samples end to end.
struct Handle {
  std::uint64_t serial = 0;
  std::int64_t key = -1;
  std::shared_ptr<Tile> hold;
};
constexpr int kHandleBits = 10;
constexpr std::size_t kHandles = std::size_t{1} << kHandleBits;
thread_local std::array<Handle, kHandles> t_handles;

/// The column a thread gathered last, for the store that gathered it.
struct Gathered {
  FitWorkspace ws;
  std::uint64_t serial = 0;
};
thread_local Gathered t_gathered;

}  // namespace

/// The memory of tiles: blocks of the full tile's size carved from 2 MB slabs mapped populated,
/// and the blocks of tiles that left memory reused for the next ones. A field run allocates
/// millions of tiles while as many leave; a block from malloc cost its pages' first-touch
/// faults one by one (with the heap's bookkeeping, ~20 % of a field run's planning on this
/// kind of machine). Slabs are returned when the last tile and the store are gone.
struct TileStore::BlockPool {
  static constexpr std::size_t kSlabBytes = std::size_t{2} << 20;
  std::size_t block_bytes = 0;  // a multiple of 64: blocks stay cache-line aligned
  std::mutex mutex;
  std::vector<unsigned char*> free;
  std::vector<void*> slabs;
  unsigned char* carve = nullptr;  // the rest of the newest slab
  std::size_t carve_left = 0;

  explicit BlockPool(std::size_t bytes) : block_bytes((bytes + 63) / 64 * 64) {}
  ~BlockPool() {
    for (void* s : slabs) ::munmap(s, slab_bytes());
  }
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;
  std::size_t slab_bytes() const { return std::max(kSlabBytes, block_bytes); }

  unsigned char* take() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!free.empty()) {
      unsigned char* b = free.back();
      free.pop_back();
      return b;
    }
    if (carve_left < block_bytes) {
      void* slab = ::mmap(nullptr, slab_bytes(), PROT_READ | PROT_WRITE,
                          MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
      if (slab == MAP_FAILED) throw std::bad_alloc();
      slabs.push_back(slab);
      carve = static_cast<unsigned char*>(slab);
      carve_left = slab_bytes();
    }
    unsigned char* b = carve;
    carve += block_bytes;
    carve_left -= block_bytes;
    return b;
  }
  void give(unsigned char* b) {
    std::lock_guard<std::mutex> lock(mutex);
    free.push_back(b);
  }
};

TileStore::TileStore(const std::vector<Point3>& points, const GridSpec& spec,
                     const config::MappingConfig& m, TileOptions options)
    : spec_(spec), options_(std::move(options)), serial_(g_next_serial.fetch_add(1)) {
  if (options_.tile_cells < 1 || options_.tile_yaws < 1)
    throw RunError("TileStore: tile sizes must be positive");
  if (points.empty()) throw RunError("TileStore: the cloud has no points");
  nbx_ = (spec_.nx + options_.tile_cells - 1) / options_.tile_cells;
  nby_ = (spec_.ny + options_.tile_cells - 1) / options_.tile_cells;
  nbands_ = (spec_.nyaw + options_.tile_yaws - 1) / options_.tile_yaws;
  chunk_tiles_ = std::max(1, kChunkCells / options_.tile_cells);
  // A full tile's arrays (the pool's block), and what holding it costs (Tile::memory_bytes).
  const std::size_t block_bytes = static_cast<std::size_t>(options_.tile_cells) *
                                  options_.tile_cells * options_.tile_yaws *
                                  (sizeof(CellValue) + 3);
  // Waiting tiles are memory beyond the budget: at most an eighth of it.
  if (options_.memory_bytes > 0)
    write_batch_ =
        std::clamp<std::size_t>(options_.memory_bytes / (8 * (block_bytes + 320)), 1, kWriteBatch);
  pool_ = std::make_shared<BlockPool>(block_bytes);
  index_ = std::make_unique<PointIndex>(points, fit_bucket_m(m));
  fitter_ = std::make_unique<PlaneFitter>(*index_, m);
}

TileStore::~TileStore() {
  try {
    flush();
  } catch (...) {
    // A failed write costs a later run a recomputation, never this run's results.
  }
}

const Tile& TileStore::held(int bx, int by, int band) const {
  const std::int64_t key = tile_key(bx, by, band);
  Handle& h =
      t_handles[static_cast<std::size_t>(key * 0x9E3779B97F4A7C15ull >> (64 - kHandleBits))];
  if (h.serial != serial_ || h.key != key || !h.hold->resident.load(std::memory_order_relaxed)) {
    h.hold = fetch(bx, by, band);
    h.serial = serial_;
    h.key = key;
  }
  return *h.hold;
}

const Tile& TileStore::cell_at(int ix, int iy, int k, std::size_t& i) const {
  const Tile& t = held(ix / options_.tile_cells, iy / options_.tile_cells, k / options_.tile_yaws);
  i = t.local(ix, iy, k);
  if (t.state[i].load(std::memory_order_acquire) != 1) compute_cell(t, ix, iy, k, i);
  return t;
}

void TileStore::corners(const int xs[2], const int ys[2], const int ks[2], CellValue out[8]) const {
  const int bx[2] = {xs[0] / options_.tile_cells, xs[1] / options_.tile_cells};
  const int by[2] = {ys[0] / options_.tile_cells, ys[1] / options_.tile_cells};
  const int band[2] = {ks[0] / options_.tile_yaws, ks[1] / options_.tile_yaws};
  const Tile* t = nullptr;
  std::int64_t key = -1;
  int n = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        // A tile is used only until the next lookup, which may release it.
        const std::int64_t next = tile_key(bx[i], by[j], band[k]);
        if (next != key) {
          t = &held(bx[i], by[j], band[k]);
          key = next;
        }
        const std::size_t c = t->local(xs[i], ys[j], ks[k]);
        if (t->state[c].load(std::memory_order_acquire) != 1)
          compute_cell(*t, xs[i], ys[j], ks[k], c);
        out[n++] = t->cells[c];
      }
}

void TileStore::compute_cell(const Tile& t, int ix, int iy, int k, std::size_t i) const {
  std::uint8_t expected = 0;
  if (!t.state[i].compare_exchange_strong(expected, 2, std::memory_order_acq_rel)) {
    // Another thread is fitting it: a fit takes about a microsecond.
    while (t.state[i].load(std::memory_order_acquire) != 1) std::this_thread::yield();
    return;
  }
  const double x = spec_.x_center(ix), y = spec_.y_center(iy);
  Gathered& g = t_gathered;
  if (g.serial != serial_ || g.ws.cx != x || g.ws.cy != y) {
    fitter_->gather_column(x, y, g.ws);
    g.serial = serial_;
  }
  const PlaneFit f = fitter_->fit(x, y, spec_.yaw_center(k), g.ws);
  t.cells[i] = {static_cast<float>(f.z), static_cast<float>(f.sigma), static_cast<float>(f.a),
                static_cast<float>(f.b)};
  t.flags[i] = f.unknown ? kUnknown : kFitted;
  t.occupancy[i] = options_.blocked && options_.blocked(t.cells[i], t.flags[i]) ? 1 : 0;
  t.state[i].store(1, std::memory_order_release);
  t.dirty.store(true, std::memory_order_relaxed);
  cells_computed_.fetch_add(1, std::memory_order_relaxed);
}

void TileStore::fit_column(int ix, int iy, CellValue* cells, std::uint8_t* flags) const {
  Gathered& g = t_gathered;
  mapping::fit_column(*fitter_, spec_, ix, iy, g.ws, cells, flags);
  g.serial = serial_;  // the workspace now holds this column
}

std::shared_ptr<Tile> TileStore::fetch(int bx, int by, int band) const {
  const std::int64_t key = tile_key(bx, by, band);
  const std::int64_t ck = chunk_key(bx, by);
  const bool files = !options_.folder.empty();
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto it = tiles_.find(key);
    if (it != tiles_.end()) {
      if (it->second.tile) {
        lru_.splice(lru_.begin(), lru_, it->second.lru);
        return it->second.tile;
      }
      ready_.wait(lock);  // another thread is reading it
      continue;
    }
    if (const auto p = pending_.find(key); p != pending_.end()) {
      // It left memory with unsaved cells and waits to be written: it comes back as it is.
      std::shared_ptr<Tile> back = std::move(p->second);
      pending_.erase(p);
      return admit(key, std::move(back), lock);
    }
    if (!files) break;
    Chunk& chunk = chunks_[ck];
    if (chunk.state == Chunk::kRead) break;
    if (chunk.state == Chunk::kReading) {
      ready_.wait(lock);
      continue;
    }
    // The first tile of a chunk indexes the chunk file's valid records, once per run.
    chunk.state = Chunk::kReading;
    lock.unlock();
    RecordIndex found;
    try {
      found = index_chunk(bx, by);
    } catch (...) {
      lock.lock();
      chunks_[ck].state = Chunk::kUnread;
      ready_.notify_all();
      throw;
    }
    lock.lock();
    Chunk& read = chunks_[ck];
    // Records this process appended while the file was indexed may be in both lists.
    for (auto& [k, refs] : found) {
      auto& all = read.records[k];
      all.insert(all.end(), refs.begin(), refs.end());
      std::sort(all.begin(), all.end());
      all.erase(std::unique(all.begin(), all.end()), all.end());
    }
    read.state = Chunk::kRead;
    ready_.notify_all();
  }
  std::vector<RecordRef> refs;
  if (files) {
    const auto& records = chunks_[ck].records;
    const auto r = records.find(key);
    if (r != records.end()) refs = r->second;
  }
  tiles_[key];  // reserved: others wait for it
  lock.unlock();
  std::shared_ptr<Tile> tile;
  try {
    if (!refs.empty()) tile = load_tile(bx, by, band, refs);
    if (!tile) {
      tile = allocate(bx, by, band);
      std::lock_guard<std::mutex> relock(mutex_);
      ++stats_.tiles_created;
    }
  } catch (...) {
    lock.lock();
    tiles_.erase(key);
    ready_.notify_all();
    throw;
  }
  lock.lock();
  tiles_.erase(key);
  return admit(key, std::move(tile), lock);
}

std::shared_ptr<Tile> TileStore::admit(std::int64_t key, std::shared_ptr<Tile> tile,
                                       std::unique_lock<std::mutex>& lock) const {
  std::vector<std::shared_ptr<Tile>> batch;
  std::vector<std::shared_ptr<Tile>> leaving = insert(key, tile);
  tile = tiles_.find(key)->second.tile;  // another thread's copy when it came first
  for (auto& t : leaving) {
    // Without a folder a leaving tile is dropped (its cells are fitted again if asked for).
    if (options_.folder.empty() || !t->dirty) continue;
    pending_[tile_key(t->bx, t->by, t->band)] = std::move(t);
  }
  // Written in batches: one open, lock and cut per chunk file for all of its tiles, not per tile.
  if (pending_.size() >= write_batch_ && !batch_writing_) {
    batch_writing_ = true;
    batch.reserve(pending_.size());
    for (const auto& [k, t] : pending_) batch.push_back(t);
  }
  ready_.notify_all();
  lock.unlock();
  if (!batch.empty()) {
    try {
      write(batch);
    } catch (...) {
      lock.lock();
      batch_writing_ = false;
      throw;
    }
    lock.lock();
    forget_written(batch);
    batch_writing_ = false;
  }
  return tile;
}

void TileStore::forget_written(const std::vector<std::shared_ptr<Tile>>& written) const {
  for (const auto& t : written) {
    const auto it = pending_.find(tile_key(t->bx, t->by, t->band));
    // A tile that came back and left again with new cells meanwhile still waits.
    if (it != pending_.end() && it->second == t && !t->dirty) pending_.erase(it);
  }
}

std::vector<std::shared_ptr<Tile>> TileStore::insert(std::int64_t key,
                                                     std::shared_ptr<Tile> tile) const {
  std::vector<std::shared_ptr<Tile>> leaving;
  if (tiles_.count(key)) return leaving;  // already resident (read with its chunk)
  Slot& slot = tiles_[key];
  stats_.resident_bytes += tile->memory_bytes();
  stats_.peak_resident_bytes = std::max(stats_.peak_resident_bytes, stats_.resident_bytes);
  tile->resident.store(true, std::memory_order_relaxed);
  slot.tile = std::move(tile);
  lru_.push_front(key);
  slot.lru = lru_.begin();
  // Over the budget: the least recently fetched leave (never the one just inserted).
  while (options_.memory_bytes > 0 && stats_.resident_bytes > options_.memory_bytes &&
         lru_.size() > 1) {
    const std::int64_t old = lru_.back();
    lru_.pop_back();
    const auto it = tiles_.find(old);
    stats_.resident_bytes -= it->second.tile->memory_bytes();
    it->second.tile->resident.store(false, std::memory_order_relaxed);
    leaving.push_back(std::move(it->second.tile));
    tiles_.erase(it);
    ++stats_.tiles_evicted;
  }
  return leaving;
}

std::shared_ptr<Tile> TileStore::allocate(int bx, int by, int band) const {
  auto tile = std::make_shared<Tile>();
  Tile& t = *tile;
  t.bx = bx;
  t.by = by;
  t.band = band;
  t.x0 = bx * options_.tile_cells;
  t.y0 = by * options_.tile_cells;
  t.k0 = band * options_.tile_yaws;
  t.w = std::min(options_.tile_cells, spec_.nx - t.x0);
  t.h = std::min(options_.tile_cells, spec_.ny - t.y0);
  t.d = std::min(options_.tile_yaws, spec_.nyaw - t.k0);
  const std::size_t n = t.cell_count();
  // One block of the full tile's size (edge tiles use a prefix): cells (64-byte aligned),
  // flags, occupancy, states. A cell's value is written before its state says computed, so only
  // the bytes after the values are cleared.
  unsigned char* p = pool_->take();
  t.cells = reinterpret_cast<CellValue*>(p);
  t.flags = p + n * sizeof(CellValue);
  t.occupancy = t.flags + n;
  std::memset(t.flags, 0, 2 * n);
  unsigned char* states = t.occupancy + n;
  for (std::size_t j = 0; j < n; ++j) new (states + j) std::atomic<std::uint8_t>(0);
  t.state = reinterpret_cast<std::atomic<std::uint8_t>*>(states);
  t.owner = std::shared_ptr<void>(
      p, [pool = pool_](void* b) { pool->give(static_cast<unsigned char*>(b)); });
  return tile;
}

void TileStore::flush() const {
  if (options_.folder.empty()) return;
  std::vector<std::shared_ptr<Tile>> unsaved;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, slot] : tiles_)
      if (slot.tile && slot.tile->dirty) unsaved.push_back(slot.tile);
    for (const auto& [key, t] : pending_) unsaved.push_back(t);
  }
  write(unsaved);
  std::lock_guard<std::mutex> lock(mutex_);
  forget_written(unsaved);
}

void TileStore::prebuild(int jobs, bool progress) const {
  if (options_.folder.empty()) throw RunError("prebuilding tiles needs a tile folder");
  const int ncx = (nbx_ + chunk_tiles_ - 1) / chunk_tiles_,
            ncy = (nby_ + chunk_tiles_ - 1) / chunk_tiles_;
  const std::int64_t total = static_cast<std::int64_t>(ncx) * ncy;
  std::unique_ptr<Progress> bar;
  if (progress) bar = std::make_unique<Progress>("tile chunks", total);
  tbb::task_arena arena(resolve_jobs(jobs));
  arena.execute([&] {
    tbb::parallel_for(std::int64_t(0), total, [&](std::int64_t c) {
      const int cx = static_cast<int>(c / ncy), cy = static_cast<int>(c % ncy);
      const RecordIndex saved = index_chunk(cx * chunk_tiles_, cy * chunk_tiles_);
      std::vector<std::shared_ptr<Tile>> filled;  // the chunk's tiles, written together
      for (int bx = cx * chunk_tiles_; bx < std::min(nbx_, (cx + 1) * chunk_tiles_); ++bx)
        for (int by = cy * chunk_tiles_; by < std::min(nby_, (cy + 1) * chunk_tiles_); ++by)
          for (int band = 0; band < nbands_; ++band) {
            const auto it = saved.find(tile_key(bx, by, band));
            std::shared_ptr<Tile> t;
            if (it != saved.end()) t = load_tile(bx, by, band, it->second);
            if (!t) t = allocate(bx, by, band);
            for (int ix = t->x0; ix < t->x0 + t->w; ++ix)
              for (int iy = t->y0; iy < t->y0 + t->h; ++iy)
                for (int k = t->k0; k < t->k0 + t->d; ++k) {
                  const std::size_t i = t->local(ix, iy, k);
                  if (t->state[i].load(std::memory_order_acquire) != 1)
                    compute_cell(*t, ix, iy, k, i);
                }
            if (t->dirty) filled.push_back(std::move(t));
          }
      write(std::move(filled));
      if (bar) bar->advance();
    });
  });
  if (bar) bar->finish();
}

TileStats TileStore::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  TileStats s = stats_;
  s.cells_computed = cells_computed_.load();
  return s;
}

}  // namespace uneven::mapping
