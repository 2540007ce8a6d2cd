// The terrain's frame (crop box, map area and local origin, each given or inferred from the
// cloud), the move into the local frame, and voxel-grid filtering as the authors preprocess
// (PCL's VoxelGrid centroids).
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <map>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {
namespace {

/// PCL's VoxelGrid centroids of `cloud` (fewer than 2^31 voxels).
std::vector<Point3> voxel_centroids(const pcl::PointCloud<pcl::PointXYZ>& cloud, float leaf) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud.makeShared());
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  grid.filter(filtered);
  std::vector<Point3> out;
  out.reserve(filtered.size());
  for (const auto& p : filtered) out.push_back({p.x, p.y, p.z});
  return out;
}

/// The crop box in force: given, or the map area widened by a plane fit's reach (points farther
/// out cannot change a cell), unbounded in z; no crop when the map area is inferred as well.
void resolve_crop(const config::MappingConfig& m, TerrainFrame& f) {
  if (m.crop_box) {
    f.crop_box = *m.crop_box;
    return;
  }
  f.crop_auto = true;
  if (!m.bounds) return;  // the default +-inf box
  const auto& b = *m.bounds;
  const double r = config::plane_fit_reach(m);
  f.crop_box = {b[0] - r, b[1] + r, b[2] - r, b[3] + r, -INFINITY, INFINITY};
}

/// The map area: given, or the cropped cloud's xy extent widened to whole cells of a lattice
/// anchored at the cloud frame's origin (so a shifted cloud gets the shifted grid).
void resolve_bounds(const config::MappingConfig& m, const Extent3& e, const std::string& source,
                    TerrainFrame& f) {
  if (m.bounds) {
    f.bounds = *m.bounds;
    return;
  }
  f.bounds_auto = true;
  const double res = m.xy_resolution;
  for (int axis = 0; axis < 2; ++axis) {
    // A relative epsilon keeps a coordinate that lies on a cell border from adding a cell.
    const double lo = std::floor(e.lo[axis] / res + 1e-9), hi = std::ceil(e.hi[axis] / res - 1e-9);
    f.bounds[2 * axis] = lo * res;
    f.bounds[2 * axis + 1] = std::max(hi, lo + 1.0) * res;
  }
  const double nx = std::round((f.bounds[1] - f.bounds[0]) / res),
               ny = std::round((f.bounds[3] - f.bounds[2]) / res);
  const double cells = nx * ny * config::yaw_cell_count(m);
  if (nx > 20000.0 || ny > 20000.0)
    throw InputError(source + ": the map inferred from the cloud (mapping.bounds: auto, " +
                     area_text(f.bounds) + ", from the cloud extent " + e.text() + ") would have " +
                     format_double(nx) + " x " + format_double(ny) + " x " +
                     std::to_string(config::yaw_cell_count(m)) + " = " + format_double(cells) +
                     " cells; expected at most 20000 cells per axis: set mapping.bounds "
                     "to the area to plan in, or a coarser mapping.xy_resolution or "
                     "mapping.yaw_cells");
}

/// The local origin: given, or the centre of the cropped cloud's xy extent rounded to 1 m and its
/// z centre rounded to 10 m (clouds already near z = 0 keep their heights exactly).
void resolve_origin(const config::MappingConfig& m, const Extent3& e, TerrainFrame& f) {
  if (m.origin) {
    f.origin = *m.origin;
    return;
  }
  f.origin_auto = true;
  f.origin = {std::round(0.5 * (e.lo[0] + e.hi[0])), std::round(0.5 * (e.lo[1] + e.hi[1])),
              10.0 * std::round(0.05 * (e.lo[2] + e.hi[2]))};
  for (double& v : f.origin) v += 0.0;  // -0 (a centre just below zero) prints as 0
}

bool inside(const std::array<double, 6>& cb, const WorldPoint& p) {
  return p.x >= cb[0] && p.x <= cb[1] && p.y >= cb[2] && p.y <= cb[3] && p.z >= cb[4] &&
         p.z <= cb[5];
}

std::string box_text(const std::array<double, 6>& cb) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) s += (i ? ", " : "") + format_double(cb[i]);
  return s + "]";
}

}  // namespace

PreparedCloud preprocess(const WorldCloud& cloud, const config::MappingConfig& m,
                         const std::string& source, PreprocessReport* report) {
  PreprocessReport rep;
  rep.input = cloud.points.size();
  for (const auto& p : cloud.points) rep.input_extent.add(p.x, p.y, p.z);
  PreparedCloud out;
  TerrainFrame& f = out.frame;
  resolve_crop(m, f);
  for (const auto& p : cloud.points)
    if (inside(f.crop_box, p)) rep.cropped_extent.add(p.x, p.y, p.z);
  rep.after_crop = rep.cropped_extent.points;
  if (rep.after_crop == 0)
    throw InputError(source + ": no point of " + std::to_string(rep.input) +
                     " lies inside mapping.crop_box " + box_text(f.crop_box) +
                     (f.crop_auto ? " (auto: mapping.bounds widened by a plane fit's reach)" : "") +
                     "; the cloud spans " + rep.input_extent.text());
  resolve_bounds(m, rep.cropped_extent, source, f);
  resolve_origin(m, rep.cropped_extent, f);

  // Into the local frame: the subtraction in double keeps UTM coordinates' millimetres.
  pcl::PointCloud<pcl::PointXYZ> local;
  local.reserve(rep.after_crop);
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  for (const auto& p : cloud.points) {
    if (!inside(f.crop_box, p)) continue;
    const float v[3] = {static_cast<float>(p.x - f.origin[0]),
                        static_cast<float>(p.y - f.origin[1]),
                        static_cast<float>(p.z - f.origin[2])};
    local.push_back(pcl::PointXYZ(v[0], v[1], v[2]));
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }

  Cloud& c = out.cloud;
  if (m.voxel_leaf_m > 0.0) {
    // PCL indexes voxels with a 32-bit integer and silently skips filtering when it would
    // overflow; refuse instead, so a leaf size is never ignored without a word.
    double voxels = 1.0, z_voxels = std::floor((hi[2] - lo[2]) / m.voxel_leaf_m) + 1.0;
    for (int k = 0; k < 3; ++k) voxels *= std::floor((hi[k] - lo[k]) / m.voxel_leaf_m) + 1.0;
    constexpr double kMaxVoxels = static_cast<double>(std::numeric_limits<std::int32_t>::max());
    if (z_voxels * 4.0 > kMaxVoxels)
      throw InputError(source + ": mapping.voxel_leaf_m = " + format_double(m.voxel_leaf_m) +
                       " is too small for a cloud spanning " + format_double(hi[2] - lo[2]) +
                       " m in z (the cloud spans " + rep.cropped_extent.text() +
                       "); expected a larger leaf, 0 to disable the filter, or a tighter "
                       "mapping.crop_box");
    const float leaf = static_cast<float>(m.voxel_leaf_m);
    if (voxels <= kMaxVoxels) {
      c.points = voxel_centroids(local, leaf);
    } else {
      // Field scale: PCL indexes voxels with a 32-bit integer (and silently skips filtering
      // when it would overflow), so filter square xy blocks of whole voxels one at a time. The
      // voxel lattice is absolute (floor(x / leaf), as PCL computes it), so every voxel lies in
      // one block and the centroids are those of a single pass, in another order.
      const double block = std::floor(std::sqrt(kMaxVoxels / z_voxels / 2.0));
      const float inv = 1.0f / leaf;  // PCL's inverse leaf, in float
      auto block_of = [&](float v) {
        return static_cast<std::int64_t>(std::floor(std::floor(v * inv) / block));
      };
      std::map<std::pair<std::int64_t, std::int64_t>, pcl::PointCloud<pcl::PointXYZ>> blocks;
      for (const auto& p : local) blocks[{block_of(p.x), block_of(p.y)}].push_back(p);
      local.clear();
      for (auto& [key, part] : blocks) {
        const std::vector<Point3> centroids = voxel_centroids(part, leaf);
        c.points.insert(c.points.end(), centroids.begin(), centroids.end());
        pcl::PointCloud<pcl::PointXYZ>().swap(part);
      }
    }
  } else {
    c.points.reserve(local.size());
    for (const auto& p : local) c.points.push_back({p.x, p.y, p.z});
  }
  rep.after_voxel = c.points.size();
  const auto lb = f.local_bounds();
  const double tol = 1e-4;  // a point on the border stays inside after the float rounding
  for (const auto& p : c.points)
    if (p.x >= lb[0] - tol && p.x <= lb[1] + tol && p.y >= lb[2] - tol && p.y <= lb[3] + tol)
      ++rep.inside_map;
  if (rep.inside_map == 0)
    throw InputError(source + ": no point of the cloud lies inside mapping.bounds " +
                     area_text(f.bounds) + "; the cloud spans " + rep.cropped_extent.text() +
                     " (after mapping.crop_box)");
  if (report) *report = rep;
  return out;
}

}  // namespace uneven::terrain
