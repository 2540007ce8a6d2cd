// The mapping cache file (identity, format, atomic writes, memory-mapped reads) and the caches
// folder (list, clean, cap). Obtaining a terrain's map through it is obtain.cpp.
#include "uneven/mapping/cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "uneven/config/loader.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/hash.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/builder.hpp"

namespace fs = std::filesystem;

namespace uneven::mapping {
namespace {

constexpr char kMagic[8] = {'U', 'N', 'E', 'V', 'M', 'A', 'P', '\0'};

template <std::size_t N>
std::string list_text(const std::array<double, N>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + "]";
}

std::map<std::string, std::string> parse_fields(const std::string& text) {
  std::map<std::string, std::string> out;
  for (const auto& line : split(text, '\n')) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

}  // namespace

std::uint64_t CacheIdentity::hash() const {
  Hasher h;
  h.update(text());
  return h.digest();
}

std::string CacheIdentity::text() const {
  std::string s;
  for (const auto& [k, v] : fields) s += k + "=" + v + "\n";
  return s;
}

CacheIdentity make_identity(const std::vector<Point3>& points, const config::MappingConfig& m,
                            const TerrainFrame& frame) {
  CacheIdentity id;
  auto add = [&id](const char* key, const std::string& value) {
    id.fields.emplace_back(key, value);
  };
  add("format", std::to_string(kCacheFormatVersion));
  add("cloud_points", std::to_string(points.size()));
  add("cloud_hash", hex64(hash_bytes(points.data(), points.size() * sizeof(Point3))));
  // The frame as resolved: an inferred area or origin is identified by its values.
  add("mapping.origin", list_text(frame.origin));
  add("mapping.bounds", list_text(frame.bounds));
  add("mapping.crop_box", list_text(frame.crop_box));
  add("mapping.xy_resolution", format_double(m.xy_resolution));
  if (m.yaw_layout == config::YawLayout::kReference)
    add("mapping.yaw_layout", "reference");  // 64 fixed cells: yaw_cells does not apply
  else
    add("mapping.yaw_cells", std::to_string(m.yaw_cells));
  add("mapping.ellipsoid", list_text(m.ellipsoid));
  add("mapping.iterations", std::to_string(m.iterations));
  add("mapping.forward_offset_m", format_double(m.forward_offset_m));
  add("mapping.sigma_scale", format_double(m.sigma_scale));
  add("mapping.min_points", std::to_string(m.min_points));
  add("mapping.voxel_leaf_m", format_double(m.voxel_leaf_m));
  // Only when chosen, so that the caches of today's maps keep their identity.
  if (m.surface != config::SurfaceChoice::kNearest)
    add("mapping.surface", m.surface == config::SurfaceChoice::kLowest ? "lowest" : "highest");
  return id;
}

TerrainFrame frame_of(const config::MappingConfig& m) {
  assert(m.bounds && "frame_of needs explicit mapping.bounds");
  TerrainFrame f;
  f.bounds = *m.bounds;
  if (m.origin) f.origin = *m.origin;
  if (m.crop_box) f.crop_box = *m.crop_box;
  return f;
}

std::string cache_folder(const std::string& configured) {
  if (!configured.empty()) return configured;
  std::string base;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    base = std::string(h) + "/.cache";
  } else {
    base = "/tmp";
  }
  return base + "/uneven";
}

std::string default_cache_path(const CacheIdentity& identity, const std::string& configured) {
  return cache_folder(configured) + "/" + hex64(identity.hash()) + ".map";
}

namespace {

double age_days(const fs::path& p) {
  std::error_code ec;
  const auto t = fs::last_write_time(p, ec);
  if (ec) return 0.0;
  return std::chrono::duration<double>(fs::file_time_type::clock::now() - t).count() / 86400.0;
}

/// The header's grid and cloud size, read without validating the payload.
std::string describe_cache(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "unreadable";
  char magic[8] = {};
  std::uint32_t version = 0, len = 0;
  std::string header;
  const bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, kMagic, 8) == 0 &&
                  std::fread(&version, 4, 1, f) == 1 && std::fread(&len, 4, 1, f) == 1 &&
                  len < (1u << 20);
  if (ok) {
    header.resize(len);
    if (std::fread(header.data(), 1, len, f) != len) header.clear();
  }
  std::fclose(f);
  if (!ok) return "not an uneven mapping cache";
  if (version != kCacheFormatVersion)
    return "format version " + std::to_string(version) + " (stale)";
  const auto fields = parse_fields(header);
  auto get = [&](const char* k) {
    const auto it = fields.find(k);
    return it == fields.end() ? std::string("?") : it->second;
  };
  return get("nx") + " x " + get("ny") + " x " + get("nyaw") + " cells, area " +
         get("mapping.bounds") + ", origin " + get("mapping.origin") + ", " + get("cloud_points") +
         " points";
}

}  // namespace

std::vector<CacheEntry> list_caches(const std::string& folder) {
  std::vector<CacheEntry> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    CacheEntry c;
    c.path = e.path().string();
    c.age_days = age_days(e.path());
    if (e.is_directory(ec) && e.path().extension() == ".tiles") {
      // A tiled map's folder: one file per chunk of tiles with saved cells.
      std::size_t chunks = 0;
      for (const auto& t : fs::directory_iterator(e.path(), ec)) {
        c.bytes += t.file_size(ec);
        chunks += t.path().extension() == ".chunk";
      }
      c.summary = "tiled map, " + std::to_string(chunks) + " chunk files of saved tiles";
    } else if (e.is_regular_file(ec) && e.path().extension() == ".map") {
      c.bytes = e.file_size(ec);
      c.summary = describe_cache(c.path);
    } else {
      continue;
    }
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const CacheEntry& a, const CacheEntry& b) { return a.age_days > b.age_days; });
  return out;
}

std::vector<CacheEntry> clean_caches(const std::string& folder, double older_than_days, bool all) {
  std::vector<CacheEntry> removed;
  std::error_code ec;
  for (const CacheEntry& c : list_caches(folder))
    if ((all || c.age_days > older_than_days) && fs::remove_all(c.path, ec) > 0)
      removed.push_back(c);
  // Temporary files of a write that died (their writer renames them within seconds).
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".map.tmp.") != std::string::npos && age_days(e.path()) > 1.0 / 24.0) {
      CacheEntry c;
      c.path = e.path().string();
      c.bytes = e.file_size(ec);
      if (fs::remove(e.path(), ec)) removed.push_back(c);
    }
  }
  return removed;
}

std::vector<CacheEntry> enforce_cache_cap(const std::string& folder, std::uintmax_t max_bytes,
                                          const std::string& keep) {
  std::vector<CacheEntry> caches = list_caches(folder), removed;
  std::uintmax_t total = 0;
  for (const auto& c : caches) total += c.bytes;
  std::error_code ec;
  for (const auto& c : caches) {  // least recently used first
    if (total <= max_bytes) break;
    if (fs::equivalent(c.path, keep, ec)) continue;
    if (fs::remove_all(c.path, ec) > 0) {
      total -= c.bytes;
      removed.push_back(c);
    }
  }
  return removed;
}

namespace {

/// Cells start at a 64-byte boundary so a memory-mapped file can be used in place.
std::size_t payload_offset(std::size_t header_len) {
  const std::size_t end = 8 + 4 + 4 + header_len + 8;
  return (end + 63) / 64 * 64;
}

/// A read-only private mapping of a whole file, unmapped when the last owner goes.
std::shared_ptr<const void> map_file(int fd, std::size_t size) {
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  if (p == MAP_FAILED) return nullptr;
  return std::shared_ptr<const void>(
      p, [size](const void* q) { ::munmap(const_cast<void*>(q), size); });
}

}  // namespace

CacheRead read_cache(const std::string& path, const CacheIdentity& expected) {
  CacheRead r;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    r.status = CacheStatus::kMissing;
    r.message = path + ": no cache file";
    return r;
  }
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  const std::size_t file_size = stat_ok ? static_cast<std::size_t>(st.st_size) : 0;
  std::shared_ptr<const void> mapping = file_size > 0 ? map_file(fd, file_size) : nullptr;
  ::close(fd);  // the mapping stays valid
  auto corrupt = [&](const std::string& why) {
    r.status = CacheStatus::kCorrupt;
    r.message = path + ": corrupt cache (" + why + ")";
    return r;
  };
  if (!mapping) return corrupt(file_size == 0 ? "empty file" : "cannot be mapped");
  const auto* base = static_cast<const unsigned char*>(mapping.get());
  std::size_t pos = 0;
  auto take = [&](void* out, std::size_t n) {
    if (pos + n > file_size) return false;
    std::memcpy(out, base + pos, n);
    pos += n;
    return true;
  };
  char magic[8];
  std::uint32_t version = 0, header_len = 0;
  if (!take(magic, 8) || std::memcmp(magic, kMagic, 8) != 0)
    return corrupt("not an uneven mapping cache: bad magic bytes");
  if (!take(&version, 4)) return corrupt("truncated header");
  if (version != kCacheFormatVersion) {
    r.status = CacheStatus::kVersion;
    r.message = path + ": cache format version " + std::to_string(version) + ", expected " +
                std::to_string(kCacheFormatVersion);
    return r;
  }
  if (!take(&header_len, 4) || header_len > (1u << 20))
    return corrupt("truncated or oversized header");
  std::string header(header_len, '\0');
  std::uint64_t header_hash = 0;
  if (!take(header.data(), header_len) || !take(&header_hash, 8))
    return corrupt("truncated header");
  if (hash_bytes(header.data(), header.size()) != header_hash)
    return corrupt("header checksum mismatch");

  // Compare inputs field by field, so the warning can name what changed.
  const auto found = parse_fields(header);
  std::string diffs;
  for (const auto& [k, v] : expected.fields) {
    const auto it = found.find(k);
    const std::string was = it == found.end() ? "(absent)" : it->second;
    if (was != v) diffs += (diffs.empty() ? "" : "; ") + k + " was " + was + ", now " + v;
  }
  if (!diffs.empty()) {
    r.status = CacheStatus::kStale;
    r.message = path + ": cache built from other inputs: " + diffs;
    return r;
  }

  auto num = [&](const char* key) -> long long {
    const auto it = found.find(key);
    if (it == found.end()) return -1;
    return parse_int(it->second).value_or(-1);
  };
  const long long nx = num("nx"), ny = num("ny"), nyaw = num("nyaw");
  if (nx <= 0 || ny <= 0 || nyaw <= 0 || nx * ny * nyaw > 4000000000LL)
    return corrupt("bad grid size in header");
  GridSpec spec;
  {
    const auto b = found.find("grid");
    if (b == found.end()) return corrupt("missing grid line");
    const auto parts = split(b->second, ' ');
    if (parts.size() != 6) return corrupt("bad grid line");
    double v[6];
    for (int i = 0; i < 6; ++i) {
      const auto d = parse_double(parts[i]);
      if (!d || !std::isfinite(*d)) return corrupt("bad grid line");
      v[i] = *d;
    }
    spec.x_min = v[0];
    spec.y_min = v[1];
    spec.xy_resolution = v[2];
    spec.yaw_min = v[3];
    spec.yaw_resolution = v[4];
    spec.yaw_periodic = v[5] != 0.0;
    spec.nx = static_cast<int>(nx);
    spec.ny = static_cast<int>(ny);
    spec.nyaw = static_cast<int>(nyaw);
  }
  const std::size_t cells = static_cast<std::size_t>(spec.cell_count());
  const std::size_t offset = payload_offset(header_len);
  const std::size_t expected_size = offset + cells * sizeof(CellValue) + cells + 8;
  if (file_size != expected_size)
    return corrupt("file is " + std::to_string(file_size) + " bytes, expected " +
                   std::to_string(expected_size) +
                   (file_size < expected_size ? ": truncated" : ""));
  const auto* cell_data = reinterpret_cast<const CellValue*>(base + offset);
  const auto* flag_data = base + offset + cells * sizeof(CellValue);
  std::uint64_t payload_hash = 0;
  std::memcpy(&payload_hash, flag_data + cells, 8);
  if (hash_bytes(base + offset, cells * (sizeof(CellValue) + 1)) != payload_hash)
    return corrupt("data checksum mismatch");
  for (std::size_t i = 0; i < cells; ++i)
    if (flag_data[i] > kUnknown) return corrupt("bad cell flag");
  r.status = CacheStatus::kValid;
  r.map = PoseMap::view(spec, std::move(mapping), cell_data, flag_data);
  return r;
}

void write_cache(const std::string& path, const PoseMap& map, const CacheIdentity& identity) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // A unique temporary name per process and call: concurrent writers never share a file.
  std::random_device rd;
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + hex64(rd()).substr(8);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw RunError(path + ": cannot create cache file " + tmp + ": " + std::strerror(errno));
  const GridSpec& g = map.spec();
  std::string header = identity.text();
  header += "nx=" + std::to_string(g.nx) + "\nny=" + std::to_string(g.ny) +
            "\nnyaw=" + std::to_string(g.nyaw) + "\n";
  char grid[256];
  std::snprintf(grid, sizeof grid, "grid=%.17g %.17g %.17g %.17g %.17g %d\n", g.x_min, g.y_min,
                g.xy_resolution, g.yaw_min, g.yaw_resolution, g.yaw_periodic ? 1 : 0);
  header += grid;
  const std::uint32_t version = kCacheFormatVersion;
  const std::uint32_t len = static_cast<std::uint32_t>(header.size());
  const std::uint64_t header_hash = hash_bytes(header.data(), header.size());
  Hasher h;
  h.update(map.cells().data(), map.cells().size() * sizeof(CellValue));
  h.update(map.flags().data(), map.flags().size());
  const std::uint64_t payload_hash = h.digest();
  const std::string padding(payload_offset(header.size()) - (8 + 4 + 4 + header.size() + 8), '\0');
  bool ok = std::fwrite(kMagic, 1, 8, f) == 8 && std::fwrite(&version, 4, 1, f) == 1 &&
            std::fwrite(&len, 4, 1, f) == 1 &&
            std::fwrite(header.data(), 1, header.size(), f) == header.size() &&
            std::fwrite(&header_hash, 8, 1, f) == 1 &&
            std::fwrite(padding.data(), 1, padding.size(), f) == padding.size() &&
            std::fwrite(map.cells().data(), sizeof(CellValue), map.cells().size(), f) ==
                map.cells().size() &&
            std::fwrite(map.flags().data(), 1, map.flags().size(), f) == map.flags().size() &&
            std::fwrite(&payload_hash, 8, 1, f) == 1;
  ok = (std::fflush(f) == 0) && ok;
  ok = (::fsync(fileno(f)) == 0) && ok;
  const int saved_errno = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw RunError(path + ": writing the cache failed: " + std::strerror(saved_errno));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw RunError(path + ": cannot move the cache into place: " + ec.message());
  }
}

}  // namespace uneven::mapping
