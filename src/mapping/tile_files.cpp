// The tile store's files (mapping/tiles.hpp): chunk files of checksummed tile records, their
// index, reads, torn-tail repair and locked appends. The in-memory store is tiles.cpp.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "uneven/core/error.hpp"
#include "uneven/core/hash.hpp"
#include "uneven/core/log.hpp"
#include "uneven/mapping/tiles.hpp"

namespace fs = std::filesystem;

namespace uneven::mapping {
namespace {

constexpr std::uint32_t kRecordMagic = 0x33525455u;  // "UTR3", little-endian

/// The fixed head of a record in a chunk file (little-endian). After it: a bit per cell of the
/// tile (1 = computed), the computed cells' values in cell order (16 bytes each), their flag
/// bytes, and the XXH3 of the record before it.
struct RecordHead {
  std::uint32_t magic;
  std::uint32_t bytes;  ///< the whole record, hash included
  std::uint64_t identity;
  std::int32_t version, tile_cells, tile_yaws, bx, by, band, w, h, d;
  std::int32_t reserved;
};
static_assert(sizeof(RecordHead) == 56, "record head layout");

std::size_t bitmap_bytes(std::size_t n) { return (n + 7) / 8; }
std::size_t record_bytes(std::size_t n, std::size_t computed) {
  return sizeof(RecordHead) + bitmap_bytes(n) + computed * (sizeof(CellValue) + 1) + 8;
}

}  // namespace

std::string TileStore::chunk_path(int bx, int by) const {
  return options_.folder + "/" + std::to_string(bx / chunk_tiles_) + "_" +
         std::to_string(by / chunk_tiles_) + ".chunk";
}

namespace {

/// What a valid record holds, or why it is not one. `n` is the tile's cell count.
struct RecordView {
  std::string problem;
  const unsigned char* bits = nullptr;
  const unsigned char* values = nullptr;
  const unsigned char* flags = nullptr;
};

}  // namespace

TileStore::RecordIndex TileStore::index_chunk(int bx, int by) const {
  RecordIndex out;
  const std::string path = chunk_path(bx, by);
  // The size is taken between this process's appends, so it ends on a whole record; a torn last
  // record can then only be another process's append in progress (or a killed one's).
  int fd = -1;
  std::size_t size = 0;
  {
    std::lock_guard<std::mutex> lock(append_);
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0) size = static_cast<std::size_t>(st.st_size);
  }
  if (fd < 0) return out;  // nothing saved yet
  // Populated in one call: the walk touches every page, and a fault per page cost more than it.
  void* mapped =
      size > 0 ? ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0) : MAP_FAILED;
  ::close(fd);
  if (mapped == MAP_FAILED) return out;
  const std::unique_ptr<void, std::function<void(void*)>> unmap(
      mapped, [size](void* q) { ::munmap(q, size); });
  const auto* base = static_cast<const unsigned char*>(mapped);
  const int cbx = bx / chunk_tiles_, cby = by / chunk_tiles_;
  std::int64_t rejected = 0;
  std::string first_problem;
  std::size_t pos = 0;
  while (pos + sizeof(RecordHead) + 8 <= size) {
    RecordHead hd;
    std::memcpy(&hd, base + pos, sizeof hd);
    if (hd.magic == kRecordMagic && hd.bytes >= sizeof(RecordHead) + 8 && hd.bytes > size - pos)
      break;  // the file ends inside it: an append in progress, or a killed writer's last one
    // A sound head and layout followed by the next record's head (or the end) is indexed
    // unhashed; otherwise the checksum decides, and a bad record is resynchronised past.
    std::string problem = hd.magic != kRecordMagic
                              ? "not a tile record"
                              : check_record(base + pos, size - pos, cbx, cby, false);
    if (problem.empty()) {
      const std::size_t end = pos + hd.bytes;
      std::uint32_t next_magic = 0;
      if (end + 4 <= size) std::memcpy(&next_magic, base + end, 4);
      if (end != size && next_magic != kRecordMagic)
        problem = check_record(base + pos, size - pos, cbx, cby);
    }
    if (problem.empty()) {
      out[tile_key(hd.bx, hd.by, hd.band)].push_back({pos, hd.bytes});
      pos += hd.bytes;
      continue;
    }
    // A bad record: count it and resume at the next record head (a killed writer's torn
    // record is followed by the records of later runs).
    ++rejected;
    if (first_problem.empty()) first_problem = problem;
    std::size_t next = pos + 1;
    while (next + 4 <= size) {
      std::uint32_t m = 0;
      std::memcpy(&m, base + next, 4);
      if (m == kRecordMagic) break;
      ++next;
    }
    pos = next + 4 <= size ? next : size;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.chunks_read;
  }
  count_rejected(rejected, path, first_problem);
  return out;
}

void TileStore::count_rejected(std::int64_t n, const std::string& path,
                               const std::string& problem) const {
  if (n == 0) return;
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = stats_.records_rejected == 0;
    stats_.records_rejected += n;
  }
  if (first)
    log::warn(path + ": " + problem + "; its cells are computed again (further bad records of " +
              options_.folder + " are only counted)");
}

std::string TileStore::check_record(const unsigned char* rec, std::size_t available, int cbx,
                                    int cby, bool checksum) const {
  if (available < sizeof(RecordHead) + 8) return "truncated record";
  RecordHead hd;
  std::memcpy(&hd, rec, sizeof hd);
  if (hd.bytes < sizeof(RecordHead) + 8 || hd.bytes > available) return "bad record size";
  if (checksum) {
    std::uint64_t sum = 0;
    std::memcpy(&sum, rec + hd.bytes - 8, 8);
    if (hash_bytes(rec, hd.bytes - 8) != sum) return "record checksum mismatch";
  }
  if (hd.version != static_cast<std::int32_t>(kTileFormatVersion) ||
      hd.identity != options_.identity)
    return "record of another map or format (identity or version differs)";
  if (hd.tile_cells != options_.tile_cells || hd.tile_yaws != options_.tile_yaws || hd.bx < 0 ||
      hd.by < 0 || hd.bx >= nbx_ || hd.by >= nby_ || hd.band < 0 || hd.band >= nbands_ ||
      hd.bx / chunk_tiles_ != cbx || hd.by / chunk_tiles_ != cby)
    return "record does not belong to this chunk";
  const int w = std::min(options_.tile_cells, spec_.nx - hd.bx * options_.tile_cells);
  const int h = std::min(options_.tile_cells, spec_.ny - hd.by * options_.tile_cells);
  const int d = std::min(options_.tile_yaws, spec_.nyaw - hd.band * options_.tile_yaws);
  if (hd.w != w || hd.h != h || hd.d != d) return "record of another grid";
  const std::size_t n = static_cast<std::size_t>(w) * h * d;
  if (hd.bytes < record_bytes(n, 0)) return "record size does not match its cells";
  const unsigned char* bits = rec + sizeof(RecordHead);
  std::size_t computed = 0;
  for (std::size_t j = 0; j < bitmap_bytes(n); ++j) computed += __builtin_popcount(bits[j]);
  if (record_bytes(n, computed) != hd.bytes) return "record size does not match its cells";
  const unsigned char* flags = bits + bitmap_bytes(n) + computed * sizeof(CellValue);
  for (std::size_t q = 0; q < computed; ++q)
    if (flags[q] > kUnknown) return "bad cell flag";
  return "";
}

TileStore::OpenFile::~OpenFile() {
  if (fd >= 0) ::close(fd);
}

std::shared_ptr<const TileStore::OpenFile> TileStore::open_for_reading(int bx, int by) const {
  const std::int64_t chunk = chunk_key(bx, by);
  {
    std::lock_guard<std::mutex> lock(files_mutex_);
    const auto it = open_files_.find(chunk);
    if (it != open_files_.end()) {
      file_lru_.splice(file_lru_.begin(), file_lru_, it->second);
      return it->second->second;
    }
  }
  const int fd = ::open(chunk_path(bx, by).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  auto file = std::make_shared<OpenFile>();
  file->fd = fd;
  std::lock_guard<std::mutex> lock(files_mutex_);
  if (open_files_.count(chunk)) return file;  // another thread opened it meanwhile: use ours once
  file_lru_.emplace_front(chunk, file);
  open_files_[chunk] = file_lru_.begin();
  if (file_lru_.size() > kOpenFiles) {  // closed when its last reader is done
    open_files_.erase(file_lru_.back().first);
    file_lru_.pop_back();
  }
  return file;
}

std::shared_ptr<Tile> TileStore::load_tile(int bx, int by, int band,
                                           const std::vector<RecordRef>& refs) const {
  const std::string path = chunk_path(bx, by);
  const std::shared_ptr<const OpenFile> file = open_for_reading(bx, by);
  if (!file) return nullptr;
  const int fd = file->fd;
  std::shared_ptr<Tile> t;
  std::vector<unsigned char> rec;
  std::int64_t bad = 0;
  std::string first_problem;
  for (const RecordRef& r : refs) {
    rec.resize(r.bytes);
    // The checksum is checked here (indexing left it); a changed file (another process rewrote
    // the folder) fails it too.
    std::string problem =
        ::pread(fd, rec.data(), r.bytes, static_cast<off_t>(r.offset)) ==
                static_cast<ssize_t>(r.bytes)
            ? check_record(rec.data(), r.bytes, bx / chunk_tiles_, by / chunk_tiles_)
            : "record shorter than indexed";
    if (!problem.empty()) {
      if (bad++ == 0) first_problem = std::move(problem);
      continue;
    }
    if (!t) t = allocate(bx, by, band);
    const std::size_t n = t->cell_count();
    const unsigned char* bits = rec.data() + sizeof(RecordHead);
    const unsigned char* values = bits + bitmap_bytes(n);
    std::size_t computed = 0;
    for (std::size_t j = 0; j < bitmap_bytes(n); ++j) computed += __builtin_popcount(bits[j]);
    const unsigned char* flags = values + computed * sizeof(CellValue);
    std::size_t q = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (!(bits[j / 8] >> (j % 8) & 1)) continue;
      if (t->state[j].load(std::memory_order_relaxed) != 1) {
        std::memcpy(&t->cells[j], values + q * sizeof(CellValue), sizeof(CellValue));
        t->flags[j] = flags[q];
        t->occupancy[j] = options_.blocked && options_.blocked(t->cells[j], t->flags[j]) ? 1 : 0;
        t->state[j].store(1, std::memory_order_relaxed);
      }
      ++q;
    }
  }
  count_rejected(bad, path, first_problem);
  if (t) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.tiles_loaded;
  }
  return t;
}

void TileStore::cut_torn_tail(int fd, std::int64_t chunk) const {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return;
  const auto size = static_cast<std::uint64_t>(st.st_size);
  std::uint64_t& known = whole_end_[chunk];
  std::uint64_t pos = known <= size ? known : 0;  // a smaller file was removed and begun again
  while (pos < size) {
    RecordHead hd{};
    const bool head =
        size - pos >= sizeof hd &&
        ::pread(fd, &hd, sizeof hd, static_cast<off_t>(pos)) == static_cast<ssize_t>(sizeof hd);
    if (head && hd.magic != kRecordMagic) break;  // damage no writer of ours makes: readers skip it
    if (head && hd.bytes >= sizeof(RecordHead) + 8 && hd.bytes <= size - pos) {
      pos += hd.bytes;
      continue;
    }
    if (head && hd.bytes < sizeof(RecordHead) + 8) break;
    // The file ends inside this record. A killed writer's write is a prefix of one record, so
    // no record head follows in it; if one does, the bytes are other damage and stay.
    std::vector<unsigned char> rest(size - pos);
    if (::pread(fd, rest.data(), rest.size(), static_cast<off_t>(pos)) !=
        static_cast<ssize_t>(rest.size()))
      break;
    bool later_head = false;
    for (std::size_t j = 4; j + 4 <= rest.size() && !later_head; ++j)
      later_head = std::memcmp(rest.data() + j, &kRecordMagic, 4) == 0;
    if (!later_head && ::ftruncate(fd, static_cast<off_t>(pos)) == 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.torn_tails_cut;
    }
    break;
  }
  known = pos < size ? size : pos;
}

std::vector<unsigned char> TileStore::make_record(const Tile& t) const {
  t.dirty.store(false, std::memory_order_relaxed);  // cells computed from here on mark it again
  const std::size_t n = t.cell_count();
  // A snapshot: computed cells never change; cells being computed are saved as not computed.
  std::vector<std::size_t> done;
  for (std::size_t j = 0; j < n; ++j)
    if (t.state[j].load(std::memory_order_acquire) == 1) done.push_back(j);
  if (done.empty()) return {};
  std::vector<unsigned char> record(record_bytes(n, done.size()), 0);
  RecordHead hd{};
  hd.magic = kRecordMagic;
  hd.bytes = static_cast<std::uint32_t>(record.size());
  hd.identity = options_.identity;
  hd.version = static_cast<std::int32_t>(kTileFormatVersion);
  hd.tile_cells = options_.tile_cells;
  hd.tile_yaws = options_.tile_yaws;
  hd.bx = t.bx;
  hd.by = t.by;
  hd.band = t.band;
  hd.w = t.w;
  hd.h = t.h;
  hd.d = t.d;
  std::memcpy(record.data(), &hd, sizeof hd);
  unsigned char* bits = record.data() + sizeof hd;
  unsigned char* values = bits + bitmap_bytes(n);
  unsigned char* flags = values + done.size() * sizeof(CellValue);
  for (std::size_t q = 0; q < done.size(); ++q) {
    const std::size_t j = done[q];
    bits[j / 8] = static_cast<unsigned char>(bits[j / 8] | 1u << (j % 8));
    std::memcpy(values + q * sizeof(CellValue), &t.cells[j], sizeof(CellValue));
    flags[q] = t.flags[j];
  }
  const std::uint64_t digest = hash_bytes(record.data(), record.size() - 8);
  std::memcpy(record.data() + record.size() - 8, &digest, 8);
  return record;
}

std::size_t TileStore::write(std::vector<std::shared_ptr<Tile>> tiles) const {
  if (options_.folder.empty()) return 0;
  // In file order: each chunk file is opened, locked and cut once for all of its tiles.
  std::sort(tiles.begin(), tiles.end(), [this](const auto& a, const auto& b) {
    return std::make_pair(chunk_key(a->bx, a->by), tile_key(a->bx, a->by, a->band)) <
           std::make_pair(chunk_key(b->bx, b->by), tile_key(b->bx, b->by, b->band));
  });
  std::size_t total = 0;
  for (std::size_t first = 0; first < tiles.size();) {
    const std::int64_t chunk = chunk_key(tiles[first]->bx, tiles[first]->by);
    std::size_t last = first;
    while (last < tiles.size() && chunk_key(tiles[last]->bx, tiles[last]->by) == chunk) ++last;
    // One write() per record with O_APPEND: readers see whole records or a torn last one, which
    // they skip. No fsync: a record lost to a power cut fails its checksum and is fitted again.
    const std::string path = chunk_path(tiles[first]->bx, tiles[first]->by);
    int error = 0;
    std::int64_t failed = 0;
    std::vector<std::pair<std::int64_t, RecordRef>> written;
    {
      std::lock_guard<std::mutex> lock(append_);
      constexpr int kFlags = O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC;
      int fd = ::open(path.c_str(), kFlags, 0644);
      if (fd < 0 && errno == ENOENT) {  // the folder's first tile (or it was removed meanwhile)
        std::error_code ec;
        fs::create_directories(options_.folder, ec);
        fd = ::open(path.c_str(), kFlags, 0644);
      }
      if (fd < 0) error = errno;
      if (fd >= 0) {
        // Appends and cuts of other processes wait for these (released by close, or by death).
        ::flock(fd, LOCK_EX);
        cut_torn_tail(fd, chunk);
      }
      for (std::size_t i = first; i < last; ++i) {
        const Tile& t = *tiles[i];
        const std::vector<unsigned char> record = make_record(t);
        if (record.empty()) continue;
        if (error != 0) {
          ++failed;
          continue;
        }
        const ssize_t w = ::write(fd, record.data(), record.size());
        if (w != static_cast<ssize_t>(record.size())) {
          error = w < 0 ? errno : ENOSPC;
          ++failed;
          continue;
        }
        // After an append the offset is the end of this record, whoever else appends.
        const off_t end = ::lseek(fd, 0, SEEK_CUR);
        if (end >= static_cast<off_t>(record.size())) {
          written.push_back({tile_key(t.bx, t.by, t.band),
                             {static_cast<std::uint64_t>(end) - record.size(),
                              static_cast<std::uint32_t>(record.size())}});
          whole_end_[chunk] = static_cast<std::uint64_t>(end);
        }
      }
      if (fd >= 0 && ::close(fd) != 0 && error == 0) {
        error = errno;
        failed += static_cast<std::int64_t>(written.size());
        written.clear();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.tiles_written += static_cast<std::int64_t>(written.size());
      stats_.write_failures += failed;
      // A tile that leaves memory is found again by its record (a chunk not indexed yet will
      // find it when it is).
      Chunk& c = chunks_[chunk];
      if (c.state != Chunk::kUnread)
        for (const auto& [key, ref] : written) c.records[key].push_back(ref);
    }
    total += written.size();
    if (failed > 0 && !warned_write_.exchange(true))
      log::warn(options_.folder + ": cannot save tiles (" + std::strerror(error) +
                "); this run keeps its tiles in memory and later runs fit them again");
    first = last;
  }
  return total;
}

}  // namespace uneven::mapping
