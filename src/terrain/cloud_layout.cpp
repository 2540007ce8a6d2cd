#include "cloud_layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "uneven/core/error.hpp"

namespace fs = std::filesystem;

namespace uneven::terrain::layout {
namespace {

/// Reads the text header of a PCD or PLY file (up to `end_key`), at most 64 KiB.
/// Returns false when no such line is found; `data_offset` is the byte after that line.
/// `blank_start` (when given) gets the 1-based number of the first line that begins with a
/// space, a tab or a carriage return, 0 if none.
bool read_header_lines(const std::string& path, const std::string& end_key,
                       std::vector<std::string>& lines, std::uintmax_t& data_offset,
                       std::size_t* blank_start = nullptr) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::uintmax_t offset = 0;
  if (blank_start) *blank_start = 0;
  while (offset < 65536 && std::getline(in, line)) {
    offset += line.size() + 1;
    if (blank_start && *blank_start == 0 && !line.empty() &&
        (line[0] == ' ' || line[0] == '\t' || line[0] == '\r'))
      *blank_start = lines.size() + 1;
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
    if (c == ' ' || c == '\t' || c == '\r') {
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

std::uintmax_t body_bytes(const std::string& path, std::uintmax_t data_offset) {
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  return file_size > data_offset ? file_size - data_offset : 0;
}

/// The number of data lines of an ascii body (PLY: lines not blank; PCD, `values` > 0: lines
/// not empty) and with `values` > 0, throws when one of them does not hold exactly that many
/// values (PCL would read a short point, or run the next line's values into it).
unsigned long long count_data_lines(const std::string& path, std::uintmax_t data_offset,
                                    unsigned long long values = 0) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(data_offset));
  unsigned long long n = 0;
  std::string line;
  while (std::getline(in, line)) {
    // PCL skips an empty line but reads one of blanks (or a lone carriage return) as a point.
    if (line.empty()) continue;
    const std::size_t k = words(line).size();
    if (k == 0 && values == 0) continue;
    ++n;
    if (values > 0 && k != values)
      throw InputError(path + ": data line " + std::to_string(n) + " of the ascii PCD body has " +
                       std::to_string(k) + " values; the header declares " +
                       std::to_string(values) + " per point");
  }
  return n;
}

std::string n_text(unsigned long long v) { return std::to_string(v); }

}  // namespace

PcdHeader check_pcd_header(const std::string& path) {
  PcdHeader h;
  auto bad = [&](const std::string& why) {
    return InputError(path + ": not a valid PCD file (" + why + ")");
  };
  std::size_t blank_start = 0;
  if (!read_header_lines(path, "DATA", h.lines, h.data_offset, &blank_start))
    throw bad("no 'DATA ascii|binary|binary_compressed' line in the header");
  // PCL's header parser crashes on a line that is only blanks, and drops a line that begins with
  // one (a field list PCL never sees).
  if (blank_start > 0)
    throw bad("header line " + std::to_string(blank_start) +
              " begins with a space, tab or carriage return; header lines begin with their "
              "keyword");
  std::vector<std::string> fields, sizes, types, counts;
  unsigned long long width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  for (const auto& line : h.lines) {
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
      h.data = rest[0];
    } else if (w[0] == "VERSION" || w[0] == "VIEWPOINT")
      continue;
    else
      throw bad("unknown header line '" + line.substr(0, 40) + "'");
  }
  if (fields.empty()) throw bad("no FIELDS line");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    throw bad("FIELDS, SIZE and TYPE have different lengths");
  if (!counts.empty() && counts.size() != fields.size()) throw bad("COUNT has the wrong length");
  if (width > 1000000000ULL || height > 1000000000ULL || points > 1000000000ULL)
    throw bad("more than 1e9 points declared");
  // The one leniency: WIDTH x HEIGHT left at 0 (or no WIDTH) by the writer, POINTS given.
  h.unorganised_assumed = have_points && points > 0 && width * height == 0;
  if (h.unorganised_assumed)
    h.said = (have_width ? "WIDTH " + n_text(width) : std::string("no WIDTH")) + ", HEIGHT " +
             n_text(height) + " and POINTS " + n_text(points);
  else if (!have_width)
    throw bad("no WIDTH line");
  else if (have_points && points != width * height)
    throw bad("POINTS " + n_text(points) + " differs from WIDTH " + n_text(width) + " x HEIGHT " +
              n_text(height) + " = " + n_text(width * height));
  if (width * height > 1000000000ULL) throw bad("more than 1e9 points declared");
  h.points = h.unorganised_assumed ? points : width * height;
  unsigned long long step = 0, values = 0;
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
    values += count;
  }
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    throw bad("DATA must be ascii, binary or binary_compressed, not '" + h.data + "'");

  const std::uintmax_t body = body_bytes(path, h.data_offset);
  const unsigned long long n = h.points;
  const std::string declared = h.unorganised_assumed
                                   ? h.said + " (WIDTH x HEIGHT is 0, so POINTS was taken)"
                                   : n_text(n) + " points";
  // PCL's own writer pads a binary body to whole pages, so only a short body is an error, unless
  // the count was assumed: then nothing but exactly POINTS records will do.
  if (h.data == "binary" && (body < n * step || (h.unorganised_assumed && body != n * step)))
    throw InputError(path + ": " + (body < n * step ? "truncated" : "overlong") +
                     " PCD file: the binary body has " + n_text(body) + " bytes, the header " +
                     "declares " + declared + " of " + n_text(step) +
                     " bytes = " + n_text(n * step) + " bytes");
  if (h.data == "binary_compressed") {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(h.data_offset));
    std::uint32_t sizes2[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes2), 8);
    const bool exact = !h.unorganised_assumed || body == 8ULL + sizes2[0];
    if (!in || body < 8ULL + sizes2[0] || sizes2[1] != n * step || !exact)
      throw InputError(path + ": truncated or corrupt binary_compressed PCD body (" + n_text(body) +
                       " bytes holding " + n_text(sizes2[0]) + " compressed bytes of " +
                       n_text(sizes2[1]) + "; the header declares " + declared + " of " +
                       n_text(step) + " bytes)");
  }
  // A value of an ASCII body is at least a character and a separator.
  if (h.data == "ascii" && body + 1 < n * values * 2)
    throw InputError(path + ": truncated PCD file: the ascii body has " + n_text(body) +
                     " bytes, too few for the " + declared + " of " + n_text(values) +
                     " values the header declares");
  if (h.data == "ascii") {
    const unsigned long long lines = count_data_lines(path, h.data_offset, values);
    if (lines != n)
      throw InputError(path + ": the PCD header declares " + declared + " but the ascii body " +
                       "has " + n_text(lines) + " data lines; expected exactly one per point");
  }
  return h;
}

std::string mended_pcd_header(const PcdHeader& h) {
  std::string out;
  for (const auto& line : h.lines) {
    const auto w = words(line);
    if (!w.empty() && (w[0] == "WIDTH" || w[0] == "HEIGHT")) continue;
    if (!w.empty() && w[0] == "POINTS") out += "WIDTH " + n_text(h.points) + "\nHEIGHT 1\n";
    out += line + "\n";
  }
  return out;
}

namespace {

// Vertex property types as PLY names them: code = index into kPlyTypes.
struct PlyType {
  const char* name;
  int size;
  bool is_float, is_signed;
};
constexpr std::array<PlyType, 16> kPlyTypes{{{"char", 1, false, true},
                                             {"uchar", 1, false, false},
                                             {"int8", 1, false, true},
                                             {"uint8", 1, false, false},
                                             {"short", 2, false, true},
                                             {"ushort", 2, false, false},
                                             {"int16", 2, false, true},
                                             {"uint16", 2, false, false},
                                             {"int", 4, false, true},
                                             {"uint", 4, false, false},
                                             {"int32", 4, false, true},
                                             {"uint32", 4, false, false},
                                             {"float", 4, true, true},
                                             {"float32", 4, true, true},
                                             {"double", 8, true, true},
                                             {"float64", 8, true, true}}};

/// Decodes one stored value of a PLY type, byte-swapped for big-endian files on this
/// little-endian machine.
double decode(const unsigned char* p, const PlyType& t, bool big_endian) {
  unsigned char b[8];
  for (int i = 0; i < t.size; ++i) b[i] = big_endian ? p[t.size - 1 - i] : p[i];
  if (t.is_float) {
    if (t.size == 4) {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    double v;
    std::memcpy(&v, b, 8);
    return v;
  }
  std::uint64_t u = 0;
  std::memcpy(&u, b, static_cast<std::size_t>(t.size));
  if (t.is_signed && t.size < 8 && (u >> (8 * t.size - 1)) != 0)
    u |= ~std::uint64_t{0} << (8 * t.size);  // sign extension
  return t.is_signed ? static_cast<double>(static_cast<std::int64_t>(u)) : static_cast<double>(u);
}

}  // namespace

PlyHeader check_ply_header(const std::string& path) {
  std::vector<std::string> lines;
  PlyHeader h;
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
  if (!read_header_lines(path, "end_header", lines, h.data_offset))
    throw bad("no 'end_header' line");
  bool in_vertex = false, vertex_first = false, vertex_fixed = true, seen_element = false;
  int elements = 0;
  unsigned long long vertices = 0, vertex_size = 0;
  // The fewest bytes the body can hold, over every element: a record of each is at least its
  // fixed-size properties and its lists' counts (binary), or a character and a separator per
  // property (ASCII). Bounds what PCL's reader would allocate from the header's counts.
  long double least_binary = 0.0L, least_ascii = 0.0L;
  unsigned long long element_count = 0;
  auto type_size = [](const std::string& name) {
    for (const auto& t : kPlyTypes)
      if (name == t.name) return t.size;
    return 1;
  };
  auto printable = [](std::string text) {
    for (char& c : text)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return text;
  };
  auto known_type = [](const std::string& name) {
    for (const auto& t : kPlyTypes)
      if (name == t.name) return true;
    return false;
  };
  for (const auto& line : lines) {
    const auto w = words(line);
    if (w.empty()) continue;
    // Only the lines PLY defines, each well formed: anything else reaches PCL's parser, which
    // asserts on some (found by fuzzing: a mangled element line left a face's list property in
    // the vertex element, and PCL aborted).
    const std::string& key = w[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key != "ply" && key != "format" && key != "element" && key != "property" &&
        key != "end_header")
      throw bad("unknown header line '" + printable(line.substr(0, 40)) + "'");
    if (key == "property") {
      const bool list = w.size() >= 2 && w[1] == "list";
      if (!seen_element) throw bad("a property line before any element line");
      if (list ? (w.size() != 5 || !known_type(w[2]) || !known_type(w[3]))
               : w.size() != 3 || !known_type(w[1]))
        throw bad("bad property line '" + printable(line.substr(0, 40)) + "'");
      if (list && in_vertex)
        throw bad("the vertex element has a list property ('" + printable(line.substr(0, 40)) +
                  "'), which PCL's reader cannot take");
    }
    if (w[0] == "format" && w.size() >= 2) h.format = w[1];
    if (w[0] == "element") {
      if (w.size() != 3) throw bad("bad element line '" + line.substr(0, 40) + "'");
      ++elements;
      in_vertex = w[1] == "vertex";
      if (!to_count(w[2], element_count))
        throw bad("bad count of element '" + w[1].substr(0, 40) + "'");
      if (in_vertex) {
        vertices = element_count;
        vertex_first = !seen_element;
      }
      seen_element = true;
    } else if (w[0] == "property") {
      const bool list = w.size() >= 2 && w[1] == "list";
      least_binary += static_cast<long double>(element_count) *
                      type_size(w.size() >= 3 ? w[list ? 2 : 1] : std::string());
      least_ascii += static_cast<long double>(element_count) * 2.0L;
    }
    if (w[0] == "property" && in_vertex) {
      if (w.size() >= 2 && w[1] == "list") {
        vertex_fixed = false;
        continue;
      }
      int code = -1;
      for (std::size_t i = 0; i < kPlyTypes.size(); ++i)
        if (w.size() == 3 && w[1] == kPlyTypes[i].name) code = static_cast<int>(i);
      if (code < 0) throw bad("bad property line '" + line.substr(0, 40) + "'");
      h.property_types.push_back(code);
      h.property_names.push_back(w[2]);
      vertex_size +=
          static_cast<unsigned long long>(kPlyTypes[static_cast<std::size_t>(code)].size);
    }
  }
  if (h.format != "ascii" && h.format != "binary_little_endian" && h.format != "binary_big_endian")
    throw bad("format must be ascii, binary_little_endian or binary_big_endian");
  if (vertices > 1000000000ULL) throw bad("more than 1e9 vertices declared");
  const std::uintmax_t body = body_bytes(path, h.data_offset);
  const bool binary = h.format != "ascii";
  const bool vertex_only = elements == 1 && vertex_first && vertex_fixed && vertex_size > 0;
  if (binary && vertex_first && vertex_fixed && body < vertices * vertex_size)
    throw InputError(path + ": truncated PLY file: the binary body has " + n_text(body) +
                     " bytes, the header declares " + n_text(vertices) + " vertices of " +
                     n_text(vertex_size) + " bytes");
  const long double least = binary ? least_binary : least_ascii - 1.0L;
  if (static_cast<long double>(body) < least)
    throw InputError(path + ": truncated PLY file: the body has " + n_text(body) +
                     " bytes, fewer than the " +
                     n_text(static_cast<unsigned long long>(std::min(least, 1e18L))) +
                     " bytes the elements its header declares need at the least");
  if (!vertex_only) return h;
  if (vertices == 0 && body > 0) {
    // The writer left the count at 0: count the records, when they are whole.
    const unsigned long long records =
        binary ? body / vertex_size : count_data_lines(path, h.data_offset);
    if (binary && body % vertex_size != 0)
      throw InputError(path + ": the PLY header declares element vertex 0 and its binary body " +
                       "of " + n_text(body) + " bytes is no whole number of " +
                       n_text(vertex_size) + "-byte vertices");
    if (records > 1000000000ULL) throw bad("more than 1e9 vertices in the data");
    h.count_from_data = records > 0;
    h.counted = records;
  }
  return h;
}

WorldCloud read_counted_ply(const std::string& path, const PlyHeader& h, LoadReport& rep) {
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < h.property_names.size(); ++i) {
    if (h.property_names[i] == "x") ix = static_cast<int>(i);
    if (h.property_names[i] == "y") iy = static_cast<int>(i);
    if (h.property_names[i] == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(path + ": the cloud has no x, y and z fields");
  WorldCloud cloud;
  cloud.points.reserve(static_cast<std::size_t>(h.counted));
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  const std::size_t props = h.property_types.size();
  std::vector<double> v(props);
  if (h.format == "ascii") {
    std::string line;
    unsigned long long record = 0;
    while (std::getline(in, line)) {
      const auto w = words(line);
      if (w.empty()) continue;
      ++record;
      bool ok = w.size() == props;
      for (std::size_t i = 0; ok && i < props; ++i) {
        char* end = nullptr;
        v[i] = std::strtod(w[i].c_str(), &end);
        ok = end && *end == '\0';
      }
      if (!ok)
        throw InputError(path + ": vertex " + n_text(record) + " of the ascii body: expected " +
                         n_text(props) + " numbers, got '" + line.substr(0, 60) + "'");
      cloud.points.push_back({v[static_cast<std::size_t>(ix)], v[static_cast<std::size_t>(iy)],
                              v[static_cast<std::size_t>(iz)]});
    }
  } else {
    std::vector<int> offsets(props);
    int step = 0;
    for (std::size_t i = 0; i < props; ++i) {
      offsets[i] = step;
      step += kPlyTypes[static_cast<std::size_t>(h.property_types[i])].size;
    }
    const bool big = h.format == "binary_big_endian";
    std::vector<unsigned char> record(static_cast<std::size_t>(step));
    for (unsigned long long r = 0; r < h.counted; ++r) {
      if (!in.read(reinterpret_cast<char*>(record.data()), step))
        throw InputError(path + ": truncated PLY data at vertex " + n_text(r));
      auto at = [&](int i) {
        const auto k = static_cast<std::size_t>(i);
        return decode(record.data() + offsets[k],
                      kPlyTypes[static_cast<std::size_t>(h.property_types[k])], big);
      };
      cloud.points.push_back({at(ix), at(iy), at(iz)});
    }
  }
  rep.points_in_file = cloud.points.size();
  return cloud;
}

}  // namespace uneven::terrain::layout
