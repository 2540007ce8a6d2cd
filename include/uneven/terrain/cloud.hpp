#pragma once
/// Terrain point clouds: loading (PCD, PLY, text point lists), saving, and preprocessing for
/// mapping, which also fixes the terrain's frames (CONTRACT.md section 12). PCL stays inside
/// this module's .cpp files.
#include <cstddef>
#include <string>
#include <vector>

#include "uneven/config/config.hpp"
#include "uneven/core/frame.hpp"
#include "uneven/core/types.hpp"

namespace uneven::terrain {

/// A terrain cloud in the local (map) frame [m]: single precision, small coordinates.
struct Cloud {
  std::vector<Point3> points;
};

/// A point in the cloud's own frame, as read (doubles: UTM coordinates keep millimetres) [m].
struct WorldPoint {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// A terrain cloud in its own frame, as read from a file.
struct WorldCloud {
  std::vector<WorldPoint> points;
};

/// What loading found, for the summary and warnings.
struct LoadReport {
  std::size_t points_in_file = 0;
  std::size_t dropped_nonfinite = 0;
  std::string format;    ///< "pcd (binary)", "ply (ascii)", "text (x y z)", ...
  std::string crs;       ///< rasters: the coordinate reference system and its unit; else empty
  double pixel_m = 0.0;  ///< rasters: the pixel edge (square root of its area) [m]; else 0
  Extent3 extent;        ///< of the finite points kept, cloud frame
};

/// What to keep of a file's points.
struct LoadOptions {
  std::vector<int> las_classes;  ///< LAS: the classes kept (e.g. 2 = ground); empty = all
};

/// Loads a .pcd (ascii, binary, binary_compressed), .ply (ascii, binary), .las (1.2-1.4, point
/// formats 0-10, uncompressed) or text point list (.xyz, .txt, .csv: x y z [more columns] per
/// line, space-, tab- or comma-separated, optional header line, '#' comments) with x, y, z
/// fields (other fields ignored, PLY faces ignored), coordinates as doubles whatever their
/// stored type. Non-finite points are dropped with a warning. Throws InputError naming the file
/// for: missing or unreadable file, unknown extension, LAZ (with the command that decompresses
/// it), malformed or truncated content, no x/y/z fields, zero points, no finite point.
WorldCloud load_cloud(const std::string& path, LoadReport* report = nullptr,
                      const LoadOptions& options = {});

/// Writes a local cloud as .pcd, .ply or .las (chosen by extension; LAS 1.4, point format 6,
/// 1 mm quantum, class 2), binary unless `ascii`, in single
/// precision. ASCII output keeps 9 significant digits so floats re-load exactly. Throws
/// InputError naming the path when it cannot be created, RunError on a failed write.
void save_cloud(const Cloud& cloud, const std::string& path, bool ascii);
/// The same for a cloud in its own frame, in double precision (x y z as 8-byte floats).
void save_cloud(const WorldCloud& cloud, const std::string& path, bool ascii);

struct PreprocessReport {
  std::size_t input = 0;
  std::size_t after_crop = 0;
  std::size_t after_voxel = 0;
  std::size_t inside_map = 0;  ///< points whose xy lies in the map area
  Extent3 input_extent;        ///< the cloud as given, cloud frame
  Extent3 cropped_extent;      ///< after the crop box, cloud frame
};

/// A cloud ready for mapping: points in the local frame, and the frame itself.
struct PreparedCloud {
  Cloud cloud;
  TerrainFrame frame;
};

/// Resolves the frame (mapping.crop_box, mapping.bounds and mapping.origin, each given or auto:
/// see MappingConfig), keeps the points inside the crop box, moves them into the local frame
/// (doubles subtracted, then stored as floats) and takes voxel-grid centroids
/// (mapping.voxel_leaf_m) as the authors preprocess. Throws InputError naming `source` and the
/// cloud's extent when nothing is left, no point lies inside the map area, the auto map would
/// be too large, or the voxel grid would overflow PCL's index range.
PreparedCloud preprocess(const WorldCloud& cloud, const config::MappingConfig& mapping,
                         const std::string& source, PreprocessReport* report = nullptr);

}  // namespace uneven::terrain
