#pragma once
// Single-band raster elevation models (GeoTIFF and every raster GDAL opens) as terrain points,
// read and written through GDAL's C API. Private to the terrain module: load_cloud calls read by
// extension, pipeline's scene generator calls write.
#include <array>
#include <string>
#include <vector>

#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain::raster {

/// The extensions read as rasters (lower case, with the dot).
bool is_raster_extension(const std::string& ext);

/// Every valid pixel as a point at its georeferenced centre (the geotransform, rotated ones
/// included), z = value x scale + offset; nodata and non-finite pixels dropped. Fills the
/// report's format ("raster GTiff 4000 x 4000 pixels of 0.05 m"), points (the pixels with
/// heights) and crs ("WGS 84 / UTM zone 32N
/// (EPSG:32632), metre"). Throws InputError naming the file: GDAL cannot open it, not one band,
/// no geotransform, every pixel nodata, or a geographic CRS (with the gdalwarp command that
/// reprojects it to its UTM zone). Warns when a projected CRS's unit is not the metre.
WorldCloud read(const std::string& path, LoadReport& rep);

/// A north-up or rotated grid of heights for writing: `heights` row-major, row 0 first, NaN =
/// nodata; geotransform as GDAL's (pixel corner: X = g0 + col g1 + row g2, Y = g3 + col g4 + row
/// g5); `epsg` 0 for no CRS.
struct Grid {
  int width = 0, height = 0;
  std::array<double, 6> geotransform{};
  std::vector<float> heights;
  int epsg = 0;
};

/// Writes a GeoTIFF (float32, deflate, nodata -9999). Throws InputError for an unknown EPSG code
/// or an uncreatable file.
void write_geotiff(const Grid& grid, const std::string& path);

}  // namespace uneven::terrain::raster
