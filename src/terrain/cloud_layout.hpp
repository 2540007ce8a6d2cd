#pragma once
// The declared layout of PCD and PLY files, checked against their data before PCL parses them
// (PCL trusts a header and can crash on a malformed one), and the one leniency this tool adds: a
// header that leaves the point count to another line or to the data (a PCD with WIDTH x HEIGHT =
// 0 and POINTS given, a binary or ASCII PLY whose only element is `vertex 0`), as other projects
// of the field write them. Private to the terrain module.
#include <cstdint>
#include <string>
#include <vector>

#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain::layout {

/// A PCD header as checked.
struct PcdHeader {
  std::string data;                ///< ascii | binary | binary_compressed
  std::vector<std::string> lines;  ///< the header as read, up to and with the DATA line
  std::uintmax_t data_offset = 0;  ///< the body's first byte
  unsigned long long points = 0;   ///< records of the body
  /// WIDTH x HEIGHT was 0 (or WIDTH missing) while POINTS was given, and the body holds exactly
  /// POINTS records: read as an unorganised cloud of POINTS x 1; `said` is what the header said.
  bool unorganised_assumed = false;
  std::string said;
};

/// Checks fields, sizes, types and counts, the point count (WIDTH x HEIGHT against POINTS) and
/// that the body holds the declared records (exactly them where the count was assumed; PCL's
/// writer pads binary bodies to whole pages, so a longer body is read otherwise). Throws InputError
/// naming the file and the numbers on any mismatch other than the leniency above.
PcdHeader check_pcd_header(const std::string& path);

/// The header with WIDTH POINTS and HEIGHT 1, for PCL's header parser.
std::string mended_pcd_header(const PcdHeader& h);

/// A PLY header as checked.
struct PlyHeader {
  std::string format;              ///< ascii | binary_little_endian | binary_big_endian
  std::uintmax_t data_offset = 0;  ///< the body's first byte
  /// `element vertex 0` as the only element, fixed-size properties, and a body of a whole number
  /// of records (binary) or of lines (ASCII): the vertices are counted from the data.
  bool count_from_data = false;
  unsigned long long counted = 0;   ///< records found when count_from_data
  std::vector<int> property_types;  ///< of the vertex element (internal codes)
  std::vector<std::string> property_names;
  std::string format_text() const {
    return format == "ascii" ? "ply (ascii)" : "ply (" + format + ")";
  }
};

/// Checks the PLY header and, where the vertex element comes first with fixed-size properties,
/// that a binary body holds the declared vertices. Throws InputError naming the file and the
/// numbers.
PlyHeader check_ply_header(const std::string& path);

/// Reads x, y, z of a PLY with count_from_data (PCL's reader would read zero vertices).
WorldCloud read_counted_ply(const std::string& path, const PlyHeader& h, LoadReport& rep);

}  // namespace uneven::terrain::layout
