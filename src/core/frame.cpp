#include "uneven/core/frame.hpp"

#include <cstdio>

namespace uneven {
namespace {

/// Centimetres at any magnitude a map frame has (UTM northings are 7 digits before the point).
std::string coordinate(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string Extent3::text() const {
  if (empty()) return "(no points)";
  return "x [" + coordinate(lo[0]) + ", " + coordinate(hi[0]) + "], y [" + coordinate(lo[1]) +
         ", " + coordinate(hi[1]) + "], z [" + coordinate(lo[2]) + ", " + coordinate(hi[2]) + "] m";
}

std::string area_text(const std::array<double, 4>& b) {
  return "[" + coordinate(b[0]) + ", " + coordinate(b[1]) + "] x [" + coordinate(b[2]) + ", " +
         coordinate(b[3]) + "]";
}

}  // namespace uneven
