#pragma once
/// Terrain point clouds: loading (PCD, PLY), saving, and preprocessing for mapping.
/// PCL stays inside this module's .cpp files.
#include <cstddef>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/types.hpp"

namespace uneven::terrain {

/// A terrain cloud in the map frame [m]; only coordinates are kept.
struct Cloud {
  std::vector<Point3> points;
};

/// What loading found, for the summary and warnings.
struct LoadReport {
  std::size_t points_in_file = 0;
  std::size_t dropped_nonfinite = 0;
  std::string format;  ///< "pcd (binary)", "ply (ascii)", ...
};

/// Loads a .pcd (ascii, binary, binary_compressed) or .ply (ascii, binary) cloud with x, y, z
/// fields (other fields ignored, PLY faces ignored). Non-finite points are dropped with a warning.
/// Throws InputError naming the file for: missing or unreadable file, unknown extension,
/// malformed or truncated content, no x/y/z fields, zero points, no finite point.
Cloud load_cloud(const std::string& path, LoadReport* report = nullptr);

/// Writes a cloud as .pcd or .ply (chosen by extension), binary unless `ascii`. ASCII output
/// keeps 9 significant digits so floats re-load exactly. Throws RunError on write failure.
void save_cloud(const Cloud& cloud, const std::string& path, bool ascii);

struct PreprocessReport {
  std::size_t input = 0;
  std::size_t after_crop = 0;
  std::size_t after_voxel = 0;
  std::size_t inside_map = 0;  ///< points whose xy lies in mapping.bounds
};

/// Crop box, then voxel-grid centroids (mapping.crop_box, mapping.voxel_leaf_m), as the authors
/// preprocess. Throws InputError (naming `source`) when nothing is left or no point lies inside
/// mapping.bounds, and when the voxel grid would overflow PCL's index range.
Cloud preprocess(const Cloud& cloud, const config::MappingConfig& mapping,
                 const std::string& source, PreprocessReport* report = nullptr);

}  // namespace uneven::terrain
