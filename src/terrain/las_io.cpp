#include "las_io.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"

namespace uneven::terrain::las {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "LAS is little-endian, read in place");

/// The shortest record of each point data record format, 0-10 (LAS 1.4 R15, section 2.6).
constexpr std::array<int, 11> kRecordLength{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
/// The public header's size by minor version (1.2, 1.3, 1.4).
int header_size_of(int minor) { return minor == 2 ? 227 : minor == 3 ? 235 : 375; }

template <typename T>
T get(const unsigned char* p, std::size_t offset) {
  T v;
  std::memcpy(&v, p + offset, sizeof v);
  return v;
}

template <typename T>
void put(unsigned char* p, std::size_t offset, T v) {
  std::memcpy(p + offset, &v, sizeof v);
}

std::string n_text(unsigned long long v) { return std::to_string(v); }

}  // namespace

WorldCloud read(const std::string& path, const std::vector<int>& classes, LoadReport& rep) {
  auto bad = [&](const std::string& why) {
    return InputError(path + ": not a valid LAS file (" + why + ")");
  };
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read the file's size");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open terrain file for reading");
  if (file_size < 227)
    throw bad("the file has " + n_text(file_size) + " bytes, fewer than the 227 of a LAS header");
  std::array<unsigned char, 375> h{};
  in.read(reinterpret_cast<char*>(h.data()),
          static_cast<std::streamsize>(std::min<std::uintmax_t>(file_size, h.size())));
  if (std::memcmp(h.data(), "LASF", 4) != 0) throw bad("no 'LASF' signature");
  const int major = h[24], minor = h[25];
  if (major != 1 || minor < 2 || minor > 4)
    throw bad("version " + std::to_string(major) + "." + std::to_string(minor) +
              "; expected 1.2, 1.3 or 1.4");
  const auto header_size = get<std::uint16_t>(h.data(), 94);
  if (header_size < header_size_of(minor) || header_size > file_size)
    throw bad("header size " + n_text(header_size) + "; LAS 1." + std::to_string(minor) + " has " +
              std::to_string(header_size_of(minor)) + " bytes, the file " + n_text(file_size));
  const auto data_offset = get<std::uint32_t>(h.data(), 96);
  if (data_offset < header_size || data_offset > file_size)
    throw bad("offset to point data " + n_text(data_offset) + " outside the header's end " +
              n_text(header_size) + " and the file's " + n_text(file_size) + " bytes");
  const int format = h[104];
  if (format & 0xC0)
    throw InputError(path + ": compressed (LAZ) point records; decompress first, e.g. `laszip -i " +
                     path + " -o FILE.las` or `pdal translate " + path + " FILE.las`");
  if (format > 10)
    throw bad("point data record format " + std::to_string(format) + "; expected 0 to 10");
  const auto record_length = get<std::uint16_t>(h.data(), 105);
  if (record_length < kRecordLength[static_cast<std::size_t>(format)])
    throw bad("point record length " + n_text(record_length) + ", shorter than the " +
              std::to_string(kRecordLength[static_cast<std::size_t>(format)]) +
              " bytes of format " + std::to_string(format));
  const std::uint64_t legacy = get<std::uint32_t>(h.data(), 107);
  const std::uint64_t wide = minor == 4 ? get<std::uint64_t>(h.data(), 247) : 0;
  if (minor == 4 && legacy != 0 && wide != 0 && legacy != wide)
    throw bad("legacy point count " + n_text(legacy) + " differs from the 64-bit count " +
              n_text(wide));
  const std::uint64_t count = wide != 0 ? wide : legacy;
  if (count == 0) throw InputError(path + ": the LAS file holds zero points");
  const std::uint64_t body = file_size - data_offset;
  if (count > body / record_length)
    throw InputError(path + ": truncated LAS file: " + n_text(count) + " point records of " +
                     n_text(record_length) + " bytes need " + n_text(count * record_length) +
                     " bytes after offset " + n_text(data_offset) + ", the file has " +
                     n_text(body));
  double scale[3], offset[3];
  const char* axis = "XYZ";
  for (int k = 0; k < 3; ++k) {
    scale[k] = get<double>(h.data(), 131 + 8 * static_cast<std::size_t>(k));
    offset[k] = get<double>(h.data(), 155 + 8 * static_cast<std::size_t>(k));
    if (!std::isfinite(scale[k]) || scale[k] == 0.0)
      throw bad(std::string(1, axis[k]) + " scale factor " + std::to_string(scale[k]) +
                "; expected a finite non-zero number");
    if (!std::isfinite(offset[k])) throw bad(std::string(1, axis[k]) + " offset is not finite");
  }

  std::array<bool, 256> keep{};
  keep.fill(classes.empty());
  for (int c : classes) keep[static_cast<std::size_t>(c & 0xFF)] = true;
  WorldCloud cloud;
  cloud.points.reserve(static_cast<std::size_t>(classes.empty() ? count : count / 4));
  in.seekg(static_cast<std::streamoff>(data_offset));
  constexpr std::uint64_t kChunk = 65536;
  std::vector<unsigned char> buf(static_cast<std::size_t>(kChunk * record_length));
  const std::size_t class_at = format < 6 ? 15 : 16;
  const unsigned mask = format < 6 ? 0x1F : 0xFF;
  for (std::uint64_t done = 0; done < count;) {
    const std::uint64_t n = std::min(kChunk, count - done);
    if (!in.read(reinterpret_cast<char*>(buf.data()),
                 static_cast<std::streamsize>(n * record_length)))
      throw InputError(path + ": read error in the point records after " + n_text(done));
    for (std::uint64_t i = 0; i < n; ++i) {
      const unsigned char* r = buf.data() + i * record_length;
      if (!keep[r[class_at] & mask]) continue;
      cloud.points.push_back({get<std::int32_t>(r, 0) * scale[0] + offset[0],
                              get<std::int32_t>(r, 4) * scale[1] + offset[1],
                              get<std::int32_t>(r, 8) * scale[2] + offset[2]});
    }
    done += n;
  }
  rep.points_in_file = static_cast<std::size_t>(count);
  rep.format = "las 1." + std::to_string(minor) + " (point format " + std::to_string(format) + ")";
  if (!classes.empty()) {
    std::string list;
    for (int c : classes) list += (list.empty() ? "" : ", ") + std::to_string(c);
    if (cloud.points.empty())
      throw InputError(path + ": none of its " + n_text(count) +
                       " points has a class in mapping.las_classes [" + list + "]");
    log::info(path + ": kept " + n_text(cloud.points.size()) + " of " + n_text(count) +
              " points, those of classes [" + list + "] (mapping.las_classes)");
  }
  return cloud;
}

void write(const WorldCloud& cloud, const std::string& path, const WriteOptions& o) {
  if (o.minor_version < 2 || o.minor_version > 4 || o.point_format < 0 || o.point_format > 10 ||
      (o.point_format > 5 && o.minor_version < 4))
    throw InputError(path + ": LAS 1." + std::to_string(o.minor_version) +
                     " cannot hold point format " + std::to_string(o.point_format));
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  for (const WorldPoint& p : cloud.points) {
    lo[0] = std::min(lo[0], p.x);
    lo[1] = std::min(lo[1], p.y);
    lo[2] = std::min(lo[2], p.z);
  }
  double offset[3];
  for (int k = 0; k < 3; ++k) offset[k] = cloud.points.empty() ? 0.0 : std::floor(lo[k]);
  const int header = header_size_of(o.minor_version);
  const int length = kRecordLength[static_cast<std::size_t>(o.point_format)];
  std::vector<unsigned char> records(cloud.points.size() * static_cast<std::size_t>(length), 0);
  std::int32_t qlo[3] = {INT32_MAX, INT32_MAX, INT32_MAX},
               qhi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const double v[3] = {cloud.points[i].x, cloud.points[i].y, cloud.points[i].z};
    unsigned char* r = records.data() + i * static_cast<std::size_t>(length);
    for (int k = 0; k < 3; ++k) {
      const double q = std::round((v[k] - offset[k]) / o.scale);
      if (!(std::abs(q) <= 2147483647.0))
        throw InputError(path + ": a coordinate does not fit LAS's 32 bits at the scale " +
                         std::to_string(o.scale) + " m");
      const auto qi = static_cast<std::int32_t>(q);
      put(r, 4 * static_cast<std::size_t>(k), qi);
      qlo[k] = std::min(qlo[k], qi);
      qhi[k] = std::max(qhi[k], qi);
    }
    if (o.point_format < 6) {
      r[14] = 0x09;  // return 1 of 1
      r[15] = static_cast<unsigned char>(o.classification & 0x1F);
    } else {
      r[14] = 0x11;  // return 1 of 1
      r[16] = static_cast<unsigned char>(o.classification);
    }
  }
  std::vector<unsigned char> h(static_cast<std::size_t>(header), 0);
  std::memcpy(h.data(), "LASF", 4);
  put<std::uint16_t>(h.data(), 6, o.point_format >= 6 ? 0x10 : 0);  // formats 6-10: WKT
  h[24] = 1;
  h[25] = static_cast<unsigned char>(o.minor_version);
  std::memcpy(h.data() + 26, "uneven", 6);
  std::memcpy(h.data() + 58, "uneven scene generate", 21);
  put<std::uint16_t>(h.data(), 94, static_cast<std::uint16_t>(header));
  put<std::uint32_t>(h.data(), 96, static_cast<std::uint32_t>(header));
  h[104] = static_cast<unsigned char>(o.point_format);
  put<std::uint16_t>(h.data(), 105, static_cast<std::uint16_t>(length));
  const std::uint64_t n = cloud.points.size();
  if (o.point_format < 6 && n <= 0xFFFFFFFFULL)
    put<std::uint32_t>(h.data(), 107, static_cast<std::uint32_t>(n));
  for (int k = 0; k < 3; ++k) {
    const auto s = static_cast<std::size_t>(k);
    put(h.data(), 131 + 8 * s, o.scale);
    put(h.data(), 155 + 8 * s, offset[k]);
    const bool any = n > 0;
    put(h.data(), 179 + 16 * s, any ? qhi[k] * o.scale + offset[k] : 0.0);  // max
    put(h.data(), 187 + 16 * s, any ? qlo[k] * o.scale + offset[k] : 0.0);  // min
  }
  if (o.minor_version == 4) put<std::uint64_t>(h.data(), 247, n);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot create the LAS file");
  bool ok =
      std::fwrite(h.data(), 1, h.size(), f) == h.size() &&
      (records.empty() || std::fwrite(records.data(), 1, records.size(), f) == records.size());
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw RunError(path + ": writing the LAS file failed");
}

}  // namespace uneven::terrain::las
