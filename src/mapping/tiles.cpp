#include "uneven/mapping/tiles.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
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

constexpr char kTileMagic[8] = {'U', 'N', 'E', 'V', 'T', 'I', 'L', 'E'};
constexpr std::size_t kTileHeader = 64;  // cells start here

/// The fixed header of a tile file (little-endian, padded to kTileHeader bytes). After it: a bit
/// per cell (1 = computed; a planner reads a few cells of each tile, so files hold only those),
/// the computed cells' values in cell order (16 bytes each), their flag bytes, and the XXH3 of
/// everything before.
struct TileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t reserved;
  std::uint64_t identity;
  std::int32_t tile_cells, tile_yaws, bx, by, band, w, h, d;
};
static_assert(sizeof(TileHeader) <= kTileHeader, "tile header too large");
static_assert(sizeof(std::atomic<std::uint8_t>) == 1 &&
                  std::atomic<std::uint8_t>::is_always_lock_free,
              "cell states are single lock-free bytes");

std::size_t bitmap_bytes(std::size_t n) { return (n + 7) / 8; }
std::size_t file_size_for(std::size_t n, std::size_t computed) {
  return kTileHeader + bitmap_bytes(n) + computed * (sizeof(CellValue) + 1) + 8;
}

std::atomic<std::uint64_t> g_next_serial{1};

/// A thread's recent tiles: most reads hit here and take no lock. Each entry keeps its tile
/// alive, so a tile the store drops is freed once no thread holds it.
struct Handle {
  std::uint64_t serial = 0;
  std::int64_t key = -1;
  std::shared_ptr<Tile> hold;
};
constexpr std::size_t kHandles = 64;
thread_local std::array<Handle, kHandles> t_handles;

/// The column a thread gathered last, for the store that gathered it.
struct Gathered {
  FitWorkspace ws;
  std::uint64_t serial = 0;
};
thread_local Gathered t_gathered;

}  // namespace

TileStore::TileStore(const std::vector<Point3>& points, const GridSpec& spec,
                     const config::MappingConfig& m, TileOptions options)
    : spec_(spec), m_(m), options_(std::move(options)), serial_(g_next_serial.fetch_add(1)) {
  if (options_.tile_cells < 1 || options_.tile_yaws < 1)
    throw RunError("TileStore: tile sizes must be positive");
  if (points.empty()) throw RunError("TileStore: the cloud has no points");
  nbx_ = (spec_.nx + options_.tile_cells - 1) / options_.tile_cells;
  nby_ = (spec_.ny + options_.tile_cells - 1) / options_.tile_cells;
  nbands_ = (spec_.nyaw + options_.tile_yaws - 1) / options_.tile_yaws;
  // The same buckets as the full build (builder.cpp): the gathered candidates, and so the
  // floating-point sums, come in the same order.
  index_ = std::make_unique<PointIndex>(points, std::max(0.05, 0.5 * m_.ellipsoid[0]));
  fitter_ = std::make_unique<PlaneFitter>(*index_, m_);
}

TileStore::~TileStore() {
  try {
    flush();
  } catch (...) {
    // A failed write costs a later run a recomputation, never this run's results.
  }
}

std::string TileStore::tile_path(int bx, int by, int band) const {
  return options_.folder + "/" + std::to_string(bx) + "_" + std::to_string(by) + "_" +
         std::to_string(band) + ".tile";
}

const Tile& TileStore::cell_at(int ix, int iy, int k, std::size_t& i) const {
  const int bx = ix / options_.tile_cells, by = iy / options_.tile_cells;
  const int band = k / options_.tile_yaws;
  const std::int64_t key = (static_cast<std::int64_t>(bx) * nby_ + by) * nbands_ + band;
  Handle& h = t_handles[static_cast<std::size_t>(key * 0x9E3779B97F4A7C15ull >> 58) % kHandles];
  if (h.serial != serial_ || h.key != key) {
    h.hold = fetch(bx, by, band);
    h.serial = serial_;
    h.key = key;
  }
  const Tile& t = *h.hold;
  i = t.local(ix, iy, k);
  if (t.state[i].load(std::memory_order_acquire) != 1) compute_cell(t, ix, iy, k, i);
  return t;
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
  const std::int64_t key = (static_cast<std::int64_t>(bx) * nby_ + by) * nbands_ + band;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto it = tiles_.find(key);
    if (it == tiles_.end()) break;
    if (it->second.tile) {
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.tile;
    }
    ready_.wait(lock);  // another thread is reading its file
  }
  tiles_[key];  // reserved: others wait for it
  lock.unlock();
  std::shared_ptr<Tile> tile;
  try {
    if (!options_.folder.empty()) tile = load(bx, by, band);
    if (!tile) tile = allocate(bx, by, band);
  } catch (...) {
    lock.lock();
    tiles_.erase(key);
    ready_.notify_all();
    throw;
  }
  lock.lock();
  if (tile->dirty) ++stats_.tiles_created;  // (a fresh tile is marked dirty by allocate)
  tile->dirty = false;
  Slot& slot = tiles_[key];
  slot.tile = tile;
  lru_.push_front(key);
  slot.lru = lru_.begin();
  stats_.resident_bytes += tile->memory_bytes();
  stats_.peak_resident_bytes = std::max(stats_.peak_resident_bytes, stats_.resident_bytes);
  // Over the budget: the least recently fetched leave (never the one just fetched).
  std::vector<std::shared_ptr<Tile>> leaving;
  while (options_.memory_bytes > 0 && stats_.resident_bytes > options_.memory_bytes &&
         lru_.size() > 1) {
    const std::int64_t old = lru_.back();
    lru_.pop_back();
    const auto it = tiles_.find(old);
    stats_.resident_bytes -= it->second.tile->memory_bytes();
    leaving.push_back(std::move(it->second.tile));
    tiles_.erase(it);
    ++stats_.tiles_evicted;
  }
  ready_.notify_all();
  lock.unlock();
  if (!options_.folder.empty())
    for (const auto& t : leaving)
      if (t->dirty) write(*t);
  return tile;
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
  // One zeroed block: cells (16-byte aligned by new), flags, occupancy, states.
  std::shared_ptr<unsigned char[]> block(new unsigned char[n * (sizeof(CellValue) + 3)]());
  unsigned char* p = block.get();
  t.cells = reinterpret_cast<CellValue*>(p);
  t.flags = p + n * sizeof(CellValue);
  t.occupancy = t.flags + n;
  unsigned char* states = t.occupancy + n;
  for (std::size_t j = 0; j < n; ++j) new (states + j) std::atomic<std::uint8_t>(0);
  t.state = reinterpret_cast<std::atomic<std::uint8_t>*>(states);
  t.owner = std::shared_ptr<void>(block, block.get());
  t.dirty = true;  // tells fetch that it is new
  return tile;
}

std::shared_ptr<Tile> TileStore::load(int bx, int by, int band) const {
  const std::string path = tile_path(bx, by, band);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;  // not written yet
  auto reject = [&](const std::string& why) -> std::shared_ptr<Tile> {
    bool first = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      first = stats_.tiles_rejected++ == 0;
    }
    if (first)
      log::warn(path + ": " + why + "; computing its cells again (further damaged tiles of " +
                options_.folder + " are only counted)");
    return nullptr;
  };
  struct stat st {};
  const std::size_t size = ::fstat(fd, &st) == 0 ? static_cast<std::size_t>(st.st_size) : 0;
  void* mapped =
      size >= kTileHeader + 8 ? ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : MAP_FAILED;
  ::close(fd);
  if (mapped == MAP_FAILED)
    return reject(size < kTileHeader + 8 ? "truncated tile file" : "tile file cannot be mapped");
  const std::unique_ptr<void, std::function<void(void*)>> unmap(
      mapped, [size](void* q) { ::munmap(q, size); });
  const auto* base = static_cast<const unsigned char*>(mapped);
  TileHeader hd;
  std::memcpy(&hd, base, sizeof hd);
  if (std::memcmp(hd.magic, kTileMagic, 8) != 0) return reject("not an uneven tile file");
  if (hd.version != kTileFormatVersion)
    return reject("tile format version " + std::to_string(hd.version) + ", expected " +
                  std::to_string(kTileFormatVersion));
  if (hd.identity != options_.identity) return reject("tile of another map (identity differs)");
  std::shared_ptr<Tile> tile = allocate(bx, by, band);
  Tile& t = *tile;
  if (hd.tile_cells != options_.tile_cells || hd.tile_yaws != options_.tile_yaws || hd.bx != bx ||
      hd.by != by || hd.band != band || hd.w != t.w || hd.h != t.h || hd.d != t.d)
    return reject("tile header does not match its place in the map");
  const std::size_t n = t.cell_count();
  const unsigned char* bits = base + kTileHeader;
  if (size < file_size_for(n, 0)) return reject("truncated tile file");
  std::size_t computed = 0;
  for (std::size_t j = 0; j < bitmap_bytes(n); ++j) computed += __builtin_popcount(bits[j]);
  if (size != file_size_for(n, computed))
    return reject("tile file has " + std::to_string(size) + " bytes, expected " +
                  std::to_string(file_size_for(n, computed)));
  std::uint64_t sum = 0;
  std::memcpy(&sum, base + size - 8, 8);
  if (hash_bytes(base, size - 8) != sum) return reject("tile checksum mismatch");
  const unsigned char* values = bits + bitmap_bytes(n);
  const unsigned char* flags = values + computed * sizeof(CellValue);
  for (std::size_t j = 0; j < computed; ++j)
    if (flags[j] > kUnknown) return reject("bad cell flag in tile");
  std::size_t next = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(bits[j / 8] >> (j % 8) & 1)) continue;
    std::memcpy(&t.cells[j], values + next * sizeof(CellValue), sizeof(CellValue));
    t.flags[j] = flags[next++];
    t.occupancy[j] = options_.blocked && options_.blocked(t.cells[j], t.flags[j]) ? 1 : 0;
    t.state[j].store(1, std::memory_order_relaxed);
  }
  t.dirty = false;
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.tiles_loaded;
  return tile;
}

void TileStore::write(const Tile& t) const {
  std::error_code ec;
  fs::create_directories(options_.folder, ec);
  const std::string path = tile_path(t.bx, t.by, t.band);
  t.dirty.store(false, std::memory_order_relaxed);  // cells computed from here on mark it again
  const std::size_t n = t.cell_count();
  // A snapshot: computed cells never change; cells being computed are saved as not computed.
  std::vector<std::size_t> done;
  for (std::size_t j = 0; j < n; ++j)
    if (t.state[j].load(std::memory_order_acquire) == 1) done.push_back(j);
  std::vector<unsigned char> data(file_size_for(n, done.size()) - 8, 0);
  unsigned char* bits = data.data() + kTileHeader;
  unsigned char* values = bits + bitmap_bytes(n);
  unsigned char* flags = values + done.size() * sizeof(CellValue);
  for (std::size_t q = 0; q < done.size(); ++q) {
    const std::size_t j = done[q];
    bits[j / 8] = static_cast<unsigned char>(bits[j / 8] | 1u << (j % 8));
    std::memcpy(values + q * sizeof(CellValue), &t.cells[j], sizeof(CellValue));
    flags[q] = t.flags[j];
  }
  TileHeader hd{};
  std::memcpy(hd.magic, kTileMagic, 8);
  hd.version = kTileFormatVersion;
  hd.identity = options_.identity;
  hd.tile_cells = options_.tile_cells;
  hd.tile_yaws = options_.tile_yaws;
  hd.bx = t.bx;
  hd.by = t.by;
  hd.band = t.band;
  hd.w = t.w;
  hd.h = t.h;
  hd.d = t.d;
  std::memcpy(data.data(), &hd, sizeof hd);
  const std::uint64_t digest = hash_bytes(data.data(), data.size());
  // A unique temporary name per process and thread, renamed into place when complete: a killed
  // run leaves at most a temporary file, never a damaged tile. No fsync: a tile lost to a power
  // cut fails its checksum and is computed again.
  thread_local std::mt19937_64 rng(std::random_device{}());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + hex64(rng());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  bool ok = f != nullptr;
  int error = ok ? 0 : errno;
  if (ok) {
    ok = std::fwrite(data.data(), 1, data.size(), f) == data.size() &&
         std::fwrite(&digest, 8, 1, f) == 1;
    if (!ok) error = errno;
    ok = std::fclose(f) == 0 && ok;
    if (ok) {
      fs::rename(tmp, path, ec);
      ok = !ec;
      if (!ok) error = ec.value();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (ok) {
    ++stats_.tiles_written;
    return;
  }
  std::remove(tmp.c_str());
  ++stats_.write_failures;
  if (!warned_write_.exchange(true))
    log::warn(options_.folder + ": cannot write tile files (" + std::strerror(error) +
              "); this run keeps its tiles in memory and later runs compute them again");
}

void TileStore::flush() const {
  if (options_.folder.empty()) return;
  std::vector<std::shared_ptr<Tile>> resident;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, slot] : tiles_)
      if (slot.tile && slot.tile->dirty) resident.push_back(slot.tile);
  }
  for (const auto& t : resident) write(*t);
}

void TileStore::prebuild(int jobs, bool progress) const {
  if (options_.folder.empty()) throw RunError("prebuilding tiles needs a tile folder");
  const std::int64_t total = static_cast<std::int64_t>(nbx_) * nby_ * nbands_;
  std::unique_ptr<Progress> bar;
  if (progress) bar = std::make_unique<Progress>("tiles", total);
  tbb::task_arena arena(resolve_jobs(jobs));
  arena.execute([&] {
    tbb::parallel_for(std::int64_t(0), total, [&](std::int64_t key) {
      const int band = static_cast<int>(key % nbands_);
      const int by = static_cast<int>(key / nbands_ % nby_);
      const int bx = static_cast<int>(key / nbands_ / nby_);
      std::shared_ptr<Tile> t = load(bx, by, band);
      if (!t) {
        t = allocate(bx, by, band);
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.tiles_created;
      }
      // Column by column, each gathered once for its band.
      for (int ix = t->x0; ix < t->x0 + t->w; ++ix)
        for (int iy = t->y0; iy < t->y0 + t->h; ++iy)
          for (int k = t->k0; k < t->k0 + t->d; ++k) {
            const std::size_t i = t->local(ix, iy, k);
            if (t->state[i].load(std::memory_order_acquire) != 1) compute_cell(*t, ix, iy, k, i);
          }
      if (t->dirty) write(*t);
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
