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
#include <sstream>

#include "cloud_layout.hpp"
#include "las_io.hpp"
#include "raster_io.hpp"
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

/// A PCD whose header leaves WIDTH x HEIGHT at 0 (PCL refuses it): PCL parses the header mended
/// to WIDTH POINTS, HEIGHT 1 and then the body at its real offset; the header's check has made
/// sure the body holds exactly POINTS records. Warns once naming what was assumed.
int read_unorganised_pcd(const std::string& path, const layout::PcdHeader& h,
                         pcl::PCLPointCloud2& blob) {
  pcl::PCDReader reader;
  std::istringstream mended(layout::mended_pcd_header(h));
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(mended, blob, origin, orientation, version, data_type, data_idx) < 0)
    return -1;
  int rc = -1;
  if (data_type == 0) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(h.data_offset));
    rc = reader.readBodyASCII(in, blob, version);
  } else {
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(std::filesystem::file_size(path)));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!in) return -1;
    rc = reader.readBodyBinary(bytes.data(), blob, version, data_type == 2,
                               static_cast<unsigned int>(h.data_offset));
  }
  if (rc >= 0)
    log::warn(path + ": the PCD header says " + h.said + "; read as an unorganised cloud of " +
              std::to_string(h.points) + " points (WIDTH " + std::to_string(h.points) +
              ", HEIGHT 1), the records its data holds");
  return rc;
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

WorldCloud load_cloud(const std::string& path, LoadReport* report, const LoadOptions& options) {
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
  if (ext == ".las") {
    WorldCloud points = las::read(path, options.las_classes, rep);
    return keep_finite(std::move(points), path, rep, report);
  }
  if (raster::is_raster_extension(ext)) {
    WorldCloud points = raster::read(path, rep);
    return keep_finite(std::move(points), path, rep, report);
  }
  if (ext == ".laz")
    throw InputError(path +
                     ": LAZ (compressed LAS) is not read; decompress it first, e.g. "
                     "`laszip -i " +
                     path + " -o FILE.las` or `pdal translate " + path + " FILE.las`");
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") {
    WorldCloud text = load_text_cloud(path, rep);
    return keep_finite(std::move(text), path, rep, report);
  }
  if (ext == ".pcd") {
    const layout::PcdHeader header = layout::check_pcd_header(path);
    rep.format = "pcd (" + header.data + ")";
    int rc = -1;
    try {
      rc = header.unorganised_assumed ? read_unorganised_pcd(path, header, blob)
                                      : pcl::PCDReader().read(path, blob);
    } catch (const std::exception& e) {
      throw InputError(path + ": malformed PCD content: " + e.what());
    }
    if (rc < 0)
      throw InputError(path + ": malformed or truncated PCD data (" + rep.format +
                       "; the body does not hold the points the header declares)");
  } else if (ext == ".ply") {
    const layout::PlyHeader header = layout::check_ply_header(path);
    rep.format = header.format_text();
    if (header.count_from_data) {
      WorldCloud counted = layout::read_counted_ply(path, header, rep);
      log::warn(path + ": the PLY header declares element vertex 0; read the " +
                std::to_string(counted.points.size()) + " vertices its data holds");
      return keep_finite(std::move(counted), path, rep, report);
    }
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
                     "' (expected .pcd, .ply, .las, a raster .tif/.tiff (or .vrt, .asc, .img, "
                     ".dem, .hgt, .bil, .flt) or a text point list .xyz/.txt/.csv)");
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
  } else if (ext == ".las") {
    WorldCloud world;
    world.points.reserve(cloud.points.size());
    for (const Point3& p : cloud.points) world.points.push_back({p.x, p.y, p.z});
    las::write(world, path, las::WriteOptions{});
    rc = 0;
  } else {
    throw InputError(path + ": unknown output format '" + ext + "' (expected .pcd, .ply or .las)");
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
  } else if (ext == ".las") {
    las::write(cloud, path, las::WriteOptions{});
    rc = 0;
  } else {
    throw InputError(path + ": unknown output format '" + ext + "' (expected .pcd, .ply or .las)");
  }
  if (rc < 0) throw RunError(path + ": could not write the cloud");
}

}  // namespace uneven::terrain
