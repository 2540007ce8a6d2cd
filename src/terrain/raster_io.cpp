#include "raster_io.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>

#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"

namespace uneven::terrain::raster {
namespace {

/// GDAL prints its own errors to stderr; ours name the file, so it is kept quiet and its last
/// message is quoted.
void init_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(m) : std::string("no message");
}

struct DatasetCloser {
  void operator()(void* ds) const { GDALClose(ds); }
};
using Dataset = std::unique_ptr<void, DatasetCloser>;

struct SrsDeleter {
  void operator()(void* s) const { OSRDestroySpatialReference(s); }
};
using Srs = std::unique_ptr<void, SrsDeleter>;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

bool is_raster_extension(const std::string& ext) {
  return ext == ".tif" || ext == ".tiff" || ext == ".vrt" || ext == ".asc" || ext == ".img" ||
         ext == ".dem" || ext == ".hgt" || ext == ".bil" || ext == ".flt";
}

WorldCloud read(const std::string& path, LoadReport& rep) {
  init_gdal();
  CPLErrorReset();
  const Dataset ds(GDALOpen(path.c_str(), GA_ReadOnly));
  if (!ds) throw InputError(path + ": GDAL cannot read it as a raster (" + last_gdal_error() + ")");
  const int bands = GDALGetRasterCount(ds.get());
  if (bands != 1)
    throw InputError(path + ": a raster of " + std::to_string(bands) +
                     " bands; expected one band of heights (a DEM)");
  const int w = GDALGetRasterXSize(ds.get()), h = GDALGetRasterYSize(ds.get());
  double g[6];
  if (GDALGetGeoTransform(ds.get(), g) != CE_None)
    throw InputError(path +
                     ": the raster has no geotransform (no georeferencing); expected a "
                     "DEM whose pixels have map coordinates");
  const double pixel = std::sqrt(std::abs(g[1] * g[5] - g[2] * g[4]));
  if (!(pixel > 0.0) || !std::isfinite(pixel))
    throw InputError(path + ": the raster's geotransform is degenerate (pixel area 0)");

  // The CRS: geographic coordinates are degrees, not metres.
  std::string crs = "none (coordinates taken as metres)";
  const char* wkt = GDALGetProjectionRef(ds.get());
  if (wkt && *wkt) {
    const Srs srs(OSRNewSpatialReference(wkt));
    if (srs) {
      const char* name = OSRGetName(srs.get());
      const char* code = OSRGetAuthorityCode(srs.get(), nullptr);
      const char* auth = OSRGetAuthorityName(srs.get(), nullptr);
      crs = std::string(name ? name : "unnamed CRS") +
            (code && auth ? " (" + std::string(auth) + ":" + code + ")" : std::string());
      if (OSRIsGeographic(srs.get())) {
        const double lon = g[0] + 0.5 * w * g[1] + 0.5 * h * g[2];
        const double lat = g[3] + 0.5 * w * g[4] + 0.5 * h * g[5];
        const int zone =
            std::max(1, std::min(60, static_cast<int>(std::floor((lon + 180) / 6)) + 1));
        const int epsg = (lat >= 0 ? 32600 : 32700) + zone;
        throw InputError(path + ": the raster is in a geographic CRS, " + crs +
                         ": its coordinates are degrees, not metres. Reproject it first, e.g. "
                         "to its UTM zone: gdalwarp -t_srs EPSG:" +
                         std::to_string(epsg) + " -r bilinear " + path + " OUT.tif");
      }
      char* unit = nullptr;
      const double to_m = OSRGetLinearUnits(srs.get(), &unit);
      crs += ", " + std::string(unit ? unit : "unknown unit");
      if (std::abs(to_m - 1.0) > 1e-9)
        log::warn(path + ": the raster's linear unit is " + std::string(unit ? unit : "?") + " (" +
                  fmt(to_m) +
                  " m): distances and heights are planned as metres, so the map's scale is "
                  "wrong; reproject with gdalwarp -t_srs to a metric CRS");
    }
  }
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  int ok_scale = 0, ok_offset = 0;
  const double scale = GDALGetRasterScale(band, &ok_scale);
  const double offset = GDALGetRasterOffset(band, &ok_offset);

  WorldCloud cloud;
  std::vector<double> row(static_cast<std::size_t>(w));
  for (int j = 0; j < h; ++j) {
    if (GDALRasterIO(band, GF_Read, 0, j, w, 1, row.data(), w, 1, GDT_Float64, 0, 0) != CE_None)
      throw InputError(path + ": reading row " + std::to_string(j) + " failed (" +
                       last_gdal_error() + ")");
    for (int i = 0; i < w; ++i) {
      const double v = row[static_cast<std::size_t>(i)];
      if (!std::isfinite(v) || (has_nodata && v == nodata)) continue;
      const double ci = i + 0.5, cj = j + 0.5;
      cloud.points.push_back({g[0] + ci * g[1] + cj * g[2], g[3] + ci * g[4] + cj * g[5],
                              v * (ok_scale ? scale : 1.0) + (ok_offset ? offset : 0.0)});
    }
  }
  const double pixels = static_cast<double>(w) * h;
  if (cloud.points.empty())
    throw InputError(path + ": every one of the raster's " + fmt(pixels) + " pixels is nodata (" +
                     (has_nodata ? fmt(nodata) : std::string("NaN")) + "); expected heights");
  rep.points_in_file = cloud.points.size();  // the pixels with heights
  rep.format = std::string("raster ") + GDALGetDriverShortName(GDALGetDatasetDriver(ds.get())) +
               " " + std::to_string(w) + " x " + std::to_string(h) + " pixels of " + fmt(pixel) +
               " m";
  rep.crs = crs;
  rep.pixel_m = pixel;
  return cloud;
}

void write_geotiff(const Grid& grid, const std::string& path) {
  init_gdal();
  CPLErrorReset();
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  if (!drv) throw RunError("GDAL has no GTiff driver");
  char** options = nullptr;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "TILED", "YES");
  const Dataset ds(GDALCreate(drv, path.c_str(), grid.width, grid.height, 1, GDT_Float32, options));
  CSLDestroy(options);
  if (!ds) throw InputError(path + ": cannot create the GeoTIFF (" + last_gdal_error() + ")");
  double g[6];
  for (int k = 0; k < 6; ++k) g[k] = grid.geotransform[static_cast<std::size_t>(k)];
  GDALSetGeoTransform(ds.get(), g);
  if (grid.epsg != 0) {
    const Srs srs(OSRNewSpatialReference(nullptr));
    if (OSRImportFromEPSG(srs.get(), grid.epsg) != OGRERR_NONE)
      throw InputError("--epsg " + std::to_string(grid.epsg) + ": not an EPSG code PROJ knows");
    char* wkt = nullptr;
    OSRExportToWkt(srs.get(), &wkt);
    GDALSetProjection(ds.get(), wkt);
    CPLFree(wkt);
  }
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  constexpr double kNodata = -9999.0;
  GDALSetRasterNoDataValue(band, kNodata);
  std::vector<float> row(static_cast<std::size_t>(grid.width));
  for (int j = 0; j < grid.height; ++j) {
    for (int i = 0; i < grid.width; ++i) {
      const float v = grid.heights[static_cast<std::size_t>(j) * grid.width + i];
      row[static_cast<std::size_t>(i)] = std::isfinite(v) ? v : static_cast<float>(kNodata);
    }
    if (GDALRasterIO(band, GF_Write, 0, j, grid.width, 1, row.data(), grid.width, 1, GDT_Float32, 0,
                     0) != CE_None)
      throw RunError(path + ": writing the GeoTIFF failed (" + last_gdal_error() + ")");
  }
}

}  // namespace uneven::terrain::raster
