// Cloud loading and saving through PCL (and a reader of text point lists). PCL is confined to
// this file and preprocess.cpp.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/terrain/cloud.hpp"

namespace fs = std::filesystem;

namespace uneven::terrain {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// PCL prints its own errors to stderr; ours name the file and what was expected, so PCL is kept
/// quiet unless the user asked for debug output.
void quiet_pcl() {
  pcl::console::setVerbosityLevel(log::level() <= log::Level::kDebug ? pcl::console::L_WARN
                                                                     : pcl::console::L_ALWAYS);
}

/// Reads one coordinate of point `i` whatever its stored type.
double read_field(const pcl::PCLPointCloud2& c, const pcl::PCLPointField& f, std::size_t i) {
  const std::uint8_t* p = c.data.data() + i * c.point_step + f.offset;
  switch (f.datatype) {
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case pcl::PCLPointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return std::nan("");
  }
}

/// Reads the text header of a PCD or PLY file (up to `end_key`), at most 64 KiB.
/// Returns false when no such line is found; `data_offset` is the byte after that line.
bool read_header_lines(const std::string& path, const std::string& end_key,
                       std::vector<std::string>& lines, std::uintmax_t& data_offset) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uintmax_t offset = 0;
  while (offset < 65536 && std::getline(in, line)) {
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    if (line.rfind(end_key, 0) == 0) {
      data_offset = offset;
      return true;
    }
  }
  return false;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::string w;
  for (char c : line) {
    if (c == ' ' || c == '\t') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w.push_back(c);
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

bool to_count(const std::string& s, unsigned long long& v) {
  if (s.empty() || s.size() > 12) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  v = std::stoull(s);
  return true;
}

/// PCL's PCD reader trusts its header and can crash on a malformed one, so the header is checked
/// here first: fields, sizes, types and counts agree, and a binary body is long enough.
/// Returns the DATA kind ("ascii", "binary", "binary_compressed").
std::string check_pcd_header(const std::string& path) {
  std::vector<std::string> lines;
  std::uintmax_t data_offset = 0;
  auto bad = [&](const std::string& why) {
    return InputError(path + ": not a valid PCD file (" + why + ")");
  };
  if (!read_header_lines(path, "DATA", lines, data_offset))
    throw bad("no 'DATA ascii|binary|binary_compressed' line in the header");
  std::vector<std::string> fields, sizes, types, counts;
  unsigned long long width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  std::string data;
  for (const auto& line : lines) {
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (w[0] == "FIELDS")
      fields = rest;
    else if (w[0] == "SIZE")
      sizes = rest;
    else if (w[0] == "TYPE")
      types = rest;
    else if (w[0] == "COUNT")
      counts = rest;
    else if (w[0] == "WIDTH") {
      if (rest.size() != 1 || !to_count(rest[0], width)) throw bad("bad WIDTH");
      have_width = true;
    } else if (w[0] == "HEIGHT") {
      if (rest.size() != 1 || !to_count(rest[0], height)) throw bad("bad HEIGHT");
    } else if (w[0] == "POINTS") {
      if (rest.size() != 1 || !to_count(rest[0], points)) throw bad("bad POINTS");
      have_points = true;
    } else if (w[0] == "DATA") {
      if (rest.size() != 1) throw bad("bad DATA line");
      data = rest[0];
    } else if (w[0] == "VERSION" || w[0] == "VIEWPOINT")
      continue;
    else
      throw bad("unknown header line '" + line.substr(0, 40) + "'");
  }
  if (fields.empty()) throw bad("no FIELDS line");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    throw bad("FIELDS, SIZE and TYPE have different lengths");
  if (!counts.empty() && counts.size() != fields.size()) throw bad("COUNT has the wrong length");
  if (!have_width) throw bad("no WIDTH line");
  if (have_points && points != width * height) throw bad("POINTS differs from WIDTH x HEIGHT");
  if (width * height > 1000000000ULL) throw bad("more than 1e9 points declared");
  unsigned long long step = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    unsigned long long size = 0, count = 1;
    if (!to_count(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      throw bad("SIZE of field '" + fields[i] + "' must be 1, 2, 4 or 8");
    if (types[i] != "F" && types[i] != "I" && types[i] != "U")
      throw bad("TYPE of field '" + fields[i] + "' must be F, I or U");
    if (types[i] == "F" && size != 4 && size != 8)
      throw bad("float field '" + fields[i] + "' must have SIZE 4 or 8");
    if (!counts.empty() && (!to_count(counts[i], count) || count == 0 || count > 4096))
      throw bad("bad COUNT of field '" + fields[i] + "'");
    step += size * count;
  }
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    throw bad("DATA must be ascii, binary or binary_compressed, not '" + data + "'");
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  const std::uintmax_t body = file_size > data_offset ? file_size - data_offset : 0;
  const unsigned long long n = width * height;
  if (data == "binary" && body < n * step)
    throw InputError(path + ": truncated PCD file: the binary body has " + std::to_string(body) +
                     " bytes, the header declares " + std::to_string(n) + " points of " +
                     std::to_string(step) + " bytes");
  if (data == "binary_compressed") {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(data_offset));
    std::uint32_t sizes2[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes2), 8);
    if (!in || body < 8ULL + sizes2[0] || sizes2[1] != n * step)
      throw InputError(path + ": truncated or corrupt binary_compressed PCD body");
  }
  return data;
}

/// The PLY header must be well formed before PCL's parser sees it; returns the format text.
std::string check_ply_header(const std::string& path) {
  std::vector<std::string> lines;
  std::uintmax_t data_offset = 0;
  auto bad = [&](const std::string& why) {
    return InputError(path + ": not a valid PLY file (" + why + ")");
  };
  {
    std::ifstream in(path, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (!first.empty() && first.back() == '\r') first.pop_back();
    if (first != "ply") throw bad("expected 'ply' on the first line and a 'format' line");
  }
  if (!read_header_lines(path, "end_header", lines, data_offset)) throw bad("no 'end_header' line");
  std::string format;
  bool in_vertex = false, vertex_first = false, vertex_fixed = true, seen_element = false;
  unsigned long long vertices = 0, vertex_size = 0;
  for (const auto& line : lines) {
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0] == "format" && w.size() >= 2) format = w[1];
    if (w[0] == "element") {
      if (w.size() != 3) throw bad("bad element line '" + line.substr(0, 40) + "'");
      in_vertex = w[1] == "vertex";
      if (in_vertex) {
        if (!to_count(w[2], vertices)) throw bad("bad vertex count");
        vertex_first = !seen_element;
      }
      seen_element = true;
    } else if (w[0] == "property" && in_vertex) {
      if (w.size() >= 2 && w[1] == "list") {
        vertex_fixed = false;
        continue;
      }
      static const std::pair<const char*, int> kSizes[] = {
          {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
          {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
          {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
      int size = 0;
      for (const auto& [name, s] : kSizes)
        if (w.size() == 3 && w[1] == name) size = s;
      if (size == 0) throw bad("bad property line '" + line.substr(0, 40) + "'");
      vertex_size += static_cast<unsigned long long>(size);
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw bad("format must be ascii, binary_little_endian or binary_big_endian");
  if (vertices > 1000000000ULL) throw bad("more than 1e9 vertices declared");
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  const std::uintmax_t body = file_size > data_offset ? file_size - data_offset : 0;
  if (format != "ascii" && vertex_first && vertex_fixed && body < vertices * vertex_size)
    throw InputError(path + ": truncated PLY file: the binary body has " + std::to_string(body) +
                     " bytes, the header declares " + std::to_string(vertices) + " vertices of " +
                     std::to_string(vertex_size) + " bytes");
  return format == "ascii" ? "ply (ascii)" : "ply (" + format + ")";
}

/// Writes x y z vertices as `float` or `double` properties (T), 9 or 17 significant digits in
/// ASCII so the values re-load exactly.
template <typename T, typename Points>
bool write_ply(const Points& points, const std::string& path, bool ascii) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const char* type = sizeof(T) == 8 ? "double" : "float";
  bool ok =
      std::fprintf(f,
                   "ply\nformat %s 1.0\ncomment written by uneven\nelement vertex %zu\n"
                   "property %s x\nproperty %s y\nproperty %s z\nend_header\n",
                   ascii ? "ascii" : "binary_little_endian", points.size(), type, type, type) > 0;
  for (const auto& p : points) {
    if (!ok) break;
    if (ascii) {
      ok = std::fprintf(f, sizeof(T) == 8 ? "%.17g %.17g %.17g\n" : "%.9g %.9g %.9g\n",
                        static_cast<double>(p.x), static_cast<double>(p.y),
                        static_cast<double>(p.z)) > 0;
    } else {
      const T v[3] = {static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z)};
      ok = std::fwrite(v, sizeof v, 1, f) == 1;
    }
  }
  return std::fclose(f) == 0 && ok;
}

/// A text point list: x y z [more columns] per line, separated by spaces, tabs or commas; an
/// optional header line naming the columns (x, y and z are then found by name); '#' and '//'
/// lines are comments. Every data line must have the same number of fields.
WorldCloud load_text_cloud(const std::string& path, LoadReport& rep) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open terrain file for reading");
  WorldCloud cloud;
  std::string line;
  std::size_t line_no = 0, fields = 0;
  int cx = 0, cy = 1, cz = 2;
  bool header_seen = false, data_seen = false;
  std::vector<std::string> cells;
  // Comma- (or semicolon-) separated when the line has one, else runs of blanks separate.
  auto split_fields = [&](const std::string& text) {
    cells.clear();
    const bool delimited = text.find_first_of(",;") != std::string::npos;
    std::string cell;
    bool in_cell = false;
    for (char ch : text) {
      const bool blank = ch == ' ' || ch == '\t' || ch == '\r';
      if (delimited ? (ch == ',' || ch == ';') : blank) {
        if (delimited || in_cell) cells.push_back(cell);
        cell.clear();
        in_cell = false;
      } else if (!blank) {
        cell.push_back(ch);
        in_cell = true;
      }
    }
    if (in_cell || (delimited && !cell.empty())) cells.push_back(cell);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#' || line.compare(first, 2, "//") == 0)
      continue;
    split_fields(line.substr(first));
    const std::string where = path + ":" + std::to_string(line_no);
    std::vector<double> v(cells.size());
    bool numeric = cells.size() >= 3;
    for (std::size_t i = 0; i < cells.size() && numeric; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(cells[i].c_str(), &end);
      numeric = !cells[i].empty() && end && *end == '\0';
    }
    if (!numeric) {
      if (data_seen || header_seen)
        throw InputError(where + ": expected numbers x y z [more columns] (" +
                         std::to_string(fields ? fields : 3) + " fields), got '" +
                         line.substr(0, 60) + "'");
      // The header: find x, y and z by name.
      header_seen = true;
      cx = cy = cz = -1;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::string n = cells[i];
        std::transform(n.begin(), n.end(), n.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        if (n == "x" || n == "//x") cx = static_cast<int>(i);
        if (n == "y") cy = static_cast<int>(i);
        if (n == "z") cz = static_cast<int>(i);
      }
      if (cx < 0 || cy < 0 || cz < 0)
        throw InputError(where + ": the header line names no x, y and z columns ('" +
                         line.substr(0, 60) + "')");
      fields = cells.size();
      continue;
    }
    if (!data_seen && !header_seen) fields = cells.size();
    if (cells.size() != fields)
      throw InputError(where + ": " + std::to_string(cells.size()) + " fields, expected " +
                       std::to_string(fields) + " as on the first data line");
    data_seen = true;
    ++rep.points_in_file;
    const double x = v[static_cast<std::size_t>(cx)], y = v[static_cast<std::size_t>(cy)],
                 z = v[static_cast<std::size_t>(cz)];
    cloud.points.push_back({x, y, z});
  }
  if (!data_seen) throw InputError(path + ": the point list has zero points");
  rep.format = "text (" + std::to_string(fields) + " columns)";
  return cloud;
}

/// Output files are created by fopen or PCL; a missing folder would otherwise surface as PCL's
/// "Error during open!" without the path.
void check_output_folder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(path + ": cannot write the cloud: the folder " + parent.string() +
                     " does not exist");
}

/// Drops non-finite and absurd points (beyond 1e8 m: not terrain in any map frame) with a
/// warning, and records the extent of the rest.
WorldCloud keep_finite(WorldCloud cloud, const std::string& path, LoadReport& rep,
                       LoadReport* report) {
  const std::size_t n = cloud.points.size();
  std::size_t kept = 0;
  for (const WorldPoint& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || std::abs(p.x) > 1e8 ||
        std::abs(p.y) > 1e8 || std::abs(p.z) > 1e8) {
      ++rep.dropped_nonfinite;
      continue;
    }
    cloud.points[kept++] = p;
    rep.extent.add(p.x, p.y, p.z);
  }
  cloud.points.resize(kept);
  if (cloud.points.empty())
    throw InputError(path + ": all " + std::to_string(n) +
                     " points have non-finite (NaN/Inf) or huge (> 1e8 m) coordinates");
  if (rep.dropped_nonfinite > 0)
    log::warn(path + ": dropped " + std::to_string(rep.dropped_nonfinite) + " of " +
              std::to_string(n) + " points with non-finite or huge coordinates");
  if (report) *report = rep;
  return cloud;
}

}  // namespace

WorldCloud load_cloud(const std::string& path, LoadReport* report) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": terrain file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  if (fs::file_size(path, ec) == 0) throw InputError(path + ": terrain file is empty (0 bytes)");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path + ": cannot open terrain file for reading");
  }
  quiet_pcl();
  const std::string ext = lower_extension(path);
  pcl::PCLPointCloud2 blob;
  LoadReport rep;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") {
    WorldCloud text = load_text_cloud(path, rep);
    return keep_finite(std::move(text), path, rep, report);
  }
  if (ext == ".pcd") {
    rep.format = "pcd (" + check_pcd_header(path) + ")";
    pcl::PCDReader reader;
    int rc = -1;
    try {
      rc = reader.read(path, blob);
    } catch (const std::exception& e) {
      throw InputError(path + ": malformed PCD content: " + e.what());
    }
    if (rc < 0)
      throw InputError(path + ": malformed or truncated PCD data (" + rep.format +
                       "; the body does not hold the points the header declares)");
  } else if (ext == ".ply") {
    rep.format = check_ply_header(path);
    pcl::PLYReader reader;
    int rc = -1;
    try {
      rc = reader.read(path, blob);
    } catch (const std::exception& e) {
      throw InputError(path + ": malformed PLY content: " + e.what());
    }
    if (rc < 0) throw InputError(path + ": malformed or truncated PLY data (" + rep.format + ")");
  } else {
    throw InputError(path + ": unknown terrain format '" + ext +
                     "' (expected .pcd, .ply or a text point list .xyz/.txt/.csv; LAS/LAZ: "
                     "convert first, e.g. with PDAL or CloudCompare)");
  }

  const pcl::PCLPointField* fx = nullptr;
  const pcl::PCLPointField* fy = nullptr;
  const pcl::PCLPointField* fz = nullptr;
  for (const auto& f : blob.fields) {
    if (f.name == "x") fx = &f;
    if (f.name == "y") fy = &f;
    if (f.name == "z") fz = &f;
  }
  if (!fx || !fy || !fz) throw InputError(path + ": the cloud has no x, y and z fields");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (n == 0) throw InputError(path + ": the cloud has zero points");
  if (blob.data.size() < n * blob.point_step)
    throw InputError(path + ": truncated cloud data (" + std::to_string(blob.data.size()) +
                     " bytes for " + std::to_string(n) + " points)");
  rep.points_in_file = n;

  WorldCloud cloud;
  cloud.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    cloud.points.push_back(
        {read_field(blob, *fx, i), read_field(blob, *fy, i), read_field(blob, *fz, i)});
  return keep_finite(std::move(cloud), path, rep, report);
}

void save_cloud(const Cloud& cloud, const std::string& path, bool ascii) {
  quiet_pcl();
  check_output_folder(path);
  const std::string ext = lower_extension(path);
  int rc = -1;
  if (ext == ".pcd") {
    pcl::PointCloud<pcl::PointXYZ> pc;
    pc.resize(cloud.points.size());
    for (std::size_t i = 0; i < cloud.points.size(); ++i)
      pc[i] = pcl::PointXYZ(cloud.points[i].x, cloud.points[i].y, cloud.points[i].z);
    pc.width = static_cast<std::uint32_t>(cloud.points.size());
    pc.height = 1;
    pc.is_dense = true;
    pcl::PCDWriter w;
    rc = ascii ? w.writeASCII(path, pc, 9) : w.writeBinary(path, pc);
  } else if (ext == ".ply") {
    // Written directly: PCL's PLY writer prints ASCII floats with 6 digits (points would not
    // re-load equal) and adds a camera block its own reader warns about.
    rc = write_ply<float>(cloud.points, path, ascii) ? 0 : -1;
  } else {
    throw InputError(path + ": unknown output format '" + ext + "' (expected .pcd or .ply)");
  }
  if (rc < 0) throw RunError(path + ": could not write the cloud");
}

void save_cloud(const WorldCloud& cloud, const std::string& path, bool ascii) {
  quiet_pcl();
  check_output_folder(path);
  const std::string ext = lower_extension(path);
  int rc = -1;
  if (ext == ".pcd") {
    // x y z as 8-byte floats: PCL's point types are single precision, so the blob is built here.
    pcl::PCLPointCloud2 blob;
    const char* names[3] = {"x", "y", "z"};
    for (std::uint32_t k = 0; k < 3; ++k) {
      pcl::PCLPointField f;
      f.name = names[k];
      f.offset = 8 * k;
      f.datatype = pcl::PCLPointField::FLOAT64;
      f.count = 1;
      blob.fields.push_back(f);
    }
    blob.point_step = 24;
    blob.width = static_cast<std::uint32_t>(cloud.points.size());
    blob.height = 1;
    blob.row_step = blob.point_step * blob.width;
    blob.is_dense = true;
    blob.data.resize(static_cast<std::size_t>(blob.row_step));
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const double v[3] = {cloud.points[i].x, cloud.points[i].y, cloud.points[i].z};
      std::memcpy(blob.data.data() + i * 24, v, 24);
    }
    pcl::PCDWriter w;
    rc = ascii
             ? w.writeASCII(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 17)
             : w.writeBinary(path, blob);
  } else if (ext == ".ply") {
    rc = write_ply<double>(cloud.points, path, ascii) ? 0 : -1;
  } else {
    throw InputError(path + ": unknown output format '" + ext + "' (expected .pcd or .ply)");
  }
  if (rc < 0) throw RunError(path + ": could not write the cloud");
}

}  // namespace uneven::terrain
