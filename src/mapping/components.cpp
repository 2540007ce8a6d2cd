#include "uneven/mapping/components.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include "uneven/core/error.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"

namespace uneven::mapping {

namespace {

/// Calls visit(k) for the column index k = jx * ny + jy of each of the (up to) eight xy cells
/// around (ix, iy) on the grid.
template <class Visit>
void for_each_neighbour(const GridSpec& g, int ix, int iy, Visit&& visit) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const int jx = ix + dx, jy = iy + dy;
      if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
      visit(static_cast<std::int64_t>(jx) * g.ny + jy);
    }
}

}  // namespace

std::vector<std::int64_t> largest_free_component(const TerrainMap& map) {
  const GridSpec& g = map.spec();
  const std::int64_t n = static_cast<std::int64_t>(g.nx) * g.ny;
  std::vector<std::int32_t> label(static_cast<std::size_t>(n), -1);
  std::vector<std::int64_t> best, current, stack;
  std::int32_t next = 0;
  for (std::int64_t s = 0; s < n; ++s) {
    if (label[s] >= 0 ||
        !map.column_traversable(static_cast<int>(s / g.ny), static_cast<int>(s % g.ny)))
      continue;
    current.clear();
    stack.assign(1, s);
    label[s] = next;
    while (!stack.empty()) {
      const std::int64_t c = stack.back();
      stack.pop_back();
      current.push_back(c);
      for_each_neighbour(
          g, static_cast<int>(c / g.ny), static_cast<int>(c % g.ny), [&](std::int64_t k) {
            if (label[k] >= 0 ||
                !map.column_traversable(static_cast<int>(k / g.ny), static_cast<int>(k % g.ny)))
              return;
            label[k] = next;
            stack.push_back(k);
          });
    }
    ++next;
    if (current.size() > best.size()) best = current;
  }
  std::sort(best.begin(), best.end());
  return best;
}

namespace {

/// A flood over the xy cells free at some yaw, one cell per step (closed_pocket).
class Flood {
 public:
  Flood(const TerrainMap& map, std::int64_t first) : map_(map), g_(map.spec()) {
    if (some_yaw_free(first)) {
      known_.emplace(first, true);
      stack_.push_back(first);
    }
  }
  /// Visits one cell; false once no cell is left (the region is closed).
  bool step(std::int64_t& cell) {
    if (stack_.empty()) return false;
    cell = stack_.back();
    stack_.pop_back();
    ++visited_;
    for_each_neighbour(g_, static_cast<int>(cell / g_.ny), static_cast<int>(cell % g_.ny),
                       [&](std::int64_t k) {
                         const auto [it, new_cell] = known_.try_emplace(k, false);  // tested once
                         if (!new_cell) return;
                         it->second = some_yaw_free(k);
                         if (it->second) stack_.push_back(k);
                       });
    return true;
  }
  bool started() const { return visited_ > 0 || !stack_.empty(); }
  std::int64_t visited() const { return visited_; }

 private:
  // The first free yaw ends the test, so open ground costs one yaw band of tiles and only
  // blocked cells (a pocket's rim) are read at every yaw.
  bool some_yaw_free(std::int64_t c) const {
    const int ix = static_cast<int>(c / g_.ny), iy = static_cast<int>(c % g_.ny);
    for (int k = 0; k < g_.nyaw; ++k)
      if (map_.cell_traversable(ix, iy, k)) return true;
    return false;
  }
  const TerrainMap& map_;
  const GridSpec& g_;
  std::unordered_map<std::int64_t, bool> known_;  // tested cells: free at some yaw?
  std::vector<std::int64_t> stack_;
  std::int64_t visited_ = 0;
};

}  // namespace

Pocket closed_pocket(const TerrainMap& map, double x0, double y0, double x1, double y1,
                     std::int64_t max_cells) {
  const GridSpec& g = map.spec();
  if (!std::isfinite(x0 + y0 + x1 + y1) || !g.contains(x0, y0) || !g.contains(x1, y1)) return {};
  auto column = [&](double px, double py) {
    const std::int64_t ix = std::min(g.nx - 1, static_cast<int>((px - g.x_min) / g.xy_resolution));
    const std::int64_t iy = std::min(g.ny - 1, static_cast<int>((py - g.y_min) / g.xy_resolution));
    return ix * g.ny + iy;
  };
  const std::int64_t cells[2] = {column(x0, y0), column(x1, y1)};
  if (cells[0] == cells[1]) return {};
  // Both ends flood in turn, so a pocket is found at the cost of the smaller region; a flood
  // that meets the other end's cell proves nothing.
  Flood floods[2] = {Flood(map, cells[0]), Flood(map, cells[1])};
  bool open[2] = {floods[0].started(), floods[1].started()};
  while (open[0] || open[1]) {
    for (int side = 0; side < 2; ++side) {
      if (!open[side]) continue;
      std::int64_t c = -1;
      if (!floods[side].step(c)) return {side, floods[side].visited()};
      if (c == cells[1 - side]) return {};
      if (floods[side].visited() > max_cells) open[side] = false;
    }
  }
  return {};
}

namespace {

/// A tiled map: the component is unknown without every tile, so endpoints are drawn uniformly
/// over the xy cells traversable at every yaw, each probed by a direct column fit.
std::vector<PosePair> draw_tiled_pairs(const TerrainMap& map, int count, std::uint64_t seed,
                                       double min_distance_m, const std::string& source) {
  const GridSpec& g = map.spec();
  Rng rng(seed);
  long long probes = 0, free_found = 0;
  const long long max_probes = 20000LL * count + 100000;
  auto free_pose = [&]() -> Pose2 {
    for (;;) {
      if (++probes > max_probes)
        throw InputError(source + ": pairs.random: found " + std::to_string(free_found) +
                         " free xy cells in " + std::to_string(max_probes) +
                         " probes of the tiled map, too few for " + std::to_string(count) +
                         " pairs at least " + format_double(min_distance_m) +
                         " m apart; expected more free ground (check limits.c_min, "
                         "limits.sigma_max, mapping.unknown_policy) or a smaller min_distance_m");
      const int ix = static_cast<int>(rng.index(static_cast<std::size_t>(g.nx)));
      const int iy = static_cast<int>(rng.index(static_cast<std::size_t>(g.ny)));
      if (!map.column_traversable_probe(ix, iy)) continue;
      ++free_found;
      return Pose2{g.x_center(ix), g.y_center(iy), rng.uniform(-kPi, kPi)};
    }
  };
  std::vector<PosePair> pairs;
  while (static_cast<int>(pairs.size()) < count) {
    PosePair p;
    p.start = free_pose();
    p.goal = free_pose();
    if (std::hypot(p.goal.x - p.start.x, p.goal.y - p.start.y) < std::max(min_distance_m, 1e-9))
      continue;
    p.id = static_cast<int>(pairs.size());
    pairs.push_back(p);
  }
  return pairs;
}

}  // namespace

std::vector<PosePair> draw_random_pairs(const TerrainMap& map, int count, std::uint64_t seed,
                                        double min_distance_m, const std::string& source) {
  if (map.tiles()) return draw_tiled_pairs(map, count, seed, min_distance_m, source);
  const std::vector<std::int64_t> comp = largest_free_component(map);
  if (comp.empty())
    throw InputError(source +
                     ": pairs.random: no xy cell is traversable at every yaw; "
                     "expected some free ground (check limits.c_min, limits.sigma_max and "
                     "mapping.unknown_policy)");
  const GridSpec& g = map.spec();
  Rng rng(seed);
  auto pose_at = [&](std::int64_t col) {
    return Pose2{g.x_center(static_cast<int>(col / g.ny)), g.y_center(static_cast<int>(col % g.ny)),
                 rng.uniform(-kPi, kPi)};
  };
  std::vector<PosePair> pairs;
  const long long max_tries = 1000LL * count + 10000;
  long long tries = 0;
  while (static_cast<int>(pairs.size()) < count) {
    if (++tries > max_tries)
      throw InputError(source + ": pairs.random: could not draw " + std::to_string(count) +
                       " pairs at least " + format_double(min_distance_m) +
                       " m apart in the largest traversable region (" +
                       std::to_string(comp.size()) + " cells); expected a smaller min_distance_m");
    PosePair p;
    p.start = pose_at(comp[rng.index(comp.size())]);
    p.goal = pose_at(comp[rng.index(comp.size())]);
    if (std::hypot(p.goal.x - p.start.x, p.goal.y - p.start.y) < min_distance_m) continue;
    if (min_distance_m <= 0.0 && p.goal.x == p.start.x && p.goal.y == p.start.y &&
        p.goal.yaw == p.start.yaw)
      continue;
    p.id = static_cast<int>(pairs.size());
    pairs.push_back(p);
  }
  return pairs;
}

void export_ply(const TerrainMap& map, const TerrainFrame& frame, double yaw,
                const std::string& path) {
  const GridSpec& g = map.spec();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw RunError(path + ": cannot create file: " + std::strerror(errno));
  const long long n = static_cast<long long>(g.nx) * g.ny;
  // Positions in the cloud's frame as doubles (UTM coordinates), the values as floats.
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\ncomment uneven pose map at yaw %.6f rad\n"
               "element vertex %lld\nproperty double x\nproperty double y\nproperty double z\n"
               "property float nx\nproperty float ny\nproperty float nz\nproperty float sigma\n"
               "property uchar traversable\nproperty uchar unknown\nend_header\n",
               yaw, n);
  const int k = g.yaw_cell(yaw);
  bool ok = true;
  for (int ix = 0; ix < g.nx && ok; ++ix)
    for (int iy = 0; iy < g.ny && ok; ++iy) {
      const CellValue c = map.cell(ix, iy, k);
      const float nz =
          static_cast<float>(std::sqrt(std::max(0.0, 1.0 - double(c.a) * c.a - double(c.b) * c.b)));
      const double xyz[3] = {frame.world_x(g.x_center(ix)), frame.world_y(g.y_center(iy)),
                             frame.world_z(c.z)};
      const float v[4] = {c.a, c.b, nz, c.sigma};
      const unsigned char flags[2] = {static_cast<unsigned char>(map.cell_traversable(ix, iy, k)),
                                      static_cast<unsigned char>(map.cell_unknown(ix, iy, k))};
      ok = std::fwrite(xyz, sizeof xyz, 1, f) == 1 && std::fwrite(v, sizeof v, 1, f) == 1 &&
           std::fwrite(flags, 2, 1, f) == 1;
    }
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw RunError(path + ": write failed: " + std::strerror(errno));
}

}  // namespace uneven::mapping
