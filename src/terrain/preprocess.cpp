// Crop box and voxel-grid filtering, as the authors preprocess (PCL's VoxelGrid centroids).
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain {

Cloud preprocess(const Cloud& cloud, const config::MappingConfig& m, const std::string& source,
                 PreprocessReport* report) {
  PreprocessReport rep;
  rep.input = cloud.points.size();
  const auto& cb = m.crop_box;
  pcl::PointCloud<pcl::PointXYZ> cropped;
  cropped.reserve(cloud.points.size());
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  for (const auto& p : cloud.points) {
    if (p.x < cb[0] || p.x > cb[1] || p.y < cb[2] || p.y > cb[3] || p.z < cb[4] || p.z > cb[5])
      continue;
    cropped.push_back(pcl::PointXYZ(p.x, p.y, p.z));
    const float v[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }
  rep.after_crop = cropped.size();
  if (cropped.empty())
    throw InputError(source + ": no point of " + std::to_string(rep.input) +
                     " lies inside mapping.crop_box");

  Cloud out;
  if (m.voxel_leaf_m > 0.0) {
    // PCL indexes voxels with a 32-bit integer and silently skips filtering when it would
    // overflow; refuse instead, so a leaf size is never ignored without a word.
    double voxels = 1.0;
    for (int k = 0; k < 3; ++k) voxels *= std::floor((hi[k] - lo[k]) / m.voxel_leaf_m) + 1.0;
    if (voxels > static_cast<double>(std::numeric_limits<std::int32_t>::max()))
      throw InputError(source + ": mapping.voxel_leaf_m = " + format_double(m.voxel_leaf_m) +
                       " is too small for a cloud spanning " + format_double(hi[0] - lo[0]) +
                       " x " + format_double(hi[1] - lo[1]) + " x " + format_double(hi[2] - lo[2]) +
                       " m (more than 2^31 voxels); expected a larger leaf or a tighter "
                       "mapping.crop_box");
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cropped.makeShared());
    grid.setLeafSize(static_cast<float>(m.voxel_leaf_m), static_cast<float>(m.voxel_leaf_m),
                     static_cast<float>(m.voxel_leaf_m));
    pcl::PointCloud<pcl::PointXYZ> filtered;
    grid.filter(filtered);
    out.points.reserve(filtered.size());
    for (const auto& p : filtered) out.points.push_back({p.x, p.y, p.z});
  } else {
    out.points.reserve(cropped.size());
    for (const auto& p : cropped) out.points.push_back({p.x, p.y, p.z});
  }
  rep.after_voxel = out.points.size();
  for (const auto& p : out.points)
    if (p.x >= m.bounds[0] && p.x <= m.bounds[1] && p.y >= m.bounds[2] && p.y <= m.bounds[3])
      ++rep.inside_map;
  if (rep.inside_map == 0)
    throw InputError(source + ": no point of the cloud lies inside mapping.bounds [" +
                     format_double(m.bounds[0]) + ", " + format_double(m.bounds[1]) + ", " +
                     format_double(m.bounds[2]) + ", " + format_double(m.bounds[3]) +
                     "] (cloud spans x " + format_double(lo[0]) + ".." + format_double(hi[0]) +
                     ", y " + format_double(lo[1]) + ".." + format_double(hi[1]) + ")");
  if (report) *report = rep;
  return out;
}

}  // namespace uneven::terrain
