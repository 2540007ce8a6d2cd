#include "uneven/core/path.hpp"

#include <cmath>

namespace uneven {

double path_length(const Path& path) {
  double s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    s += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return s;
}

}  // namespace uneven
