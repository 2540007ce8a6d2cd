// Raster elevation models through GDAL (issue 34): a pixel is a point at its georeferenced centre,
// north-up or rotated; nodata is dropped; geographic CRSs are refused with the reprojection.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../../src/terrain/raster_io.hpp"
#include "terrain/load_error.hpp"
#include "test_support.hpp"
#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"
#include "uneven/terrain/lattice.hpp"

namespace uneven::terrain {
namespace {

using test::TempDir;

double plane(double x, double y) { return 87.0 + 0.1 * (x - 512000.0) - 0.05 * (y - 4123000.0); }

/// A 40 x 30 grid of 0.05 m pixels whose corner (0, 0) is at (512000, 4123002), turned by
/// `angle` about that corner; heights of the plane at the pixel centres; pixel (3, 4) nodata.
raster::Grid plane_grid(double angle) {
  raster::Grid g;
  g.width = 40;
  g.height = 30;
  g.epsg = 32632;
  const double p = 0.05, c = std::cos(angle), s = std::sin(angle);
  g.geotransform = {512000.0, c * p, s * p, 4123002.0, s * p, -c * p};
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const double x =
          g.geotransform[0] + (i + 0.5) * g.geotransform[1] + (j + 0.5) * g.geotransform[2];
      const double y =
          g.geotransform[3] + (i + 0.5) * g.geotransform[4] + (j + 0.5) * g.geotransform[5];
      g.heights.push_back(i == 3 && j == 4 ? NAN : static_cast<float>(plane(x, y)));
    }
  return g;
}

TEST(Raster, PixelsArePointsAtTheirGeoreferencedCentres) {
  TempDir t;
  for (const double angle : {0.0, 0.7}) {
    const std::string path = t.file("p" + std::to_string(angle) + ".tif");
    raster::write_geotiff(plane_grid(angle), path);
    LoadReport rep;
    const WorldCloud c = load_cloud(path, &rep);
    ASSERT_EQ(c.points.size(), 40u * 30u - 1u) << path;  // the nodata pixel dropped
    EXPECT_EQ(rep.points_in_file, c.points.size());
    EXPECT_EQ(rep.format, "raster GTiff 40 x 30 pixels of 0.05 m");
    EXPECT_EQ(rep.crs, "WGS 84 / UTM zone 32N (EPSG:32632), metre");
    // Row-major from the corner: the first point is pixel (0, 0)'s centre, the last (39, 29)'s.
    const double p = 0.05, co = std::cos(angle), si = std::sin(angle);
    EXPECT_NEAR(c.points.front().x, 512000.0 + 0.5 * co * p + 0.5 * si * p, 1e-9);
    EXPECT_NEAR(c.points.front().y, 4123002.0 + 0.5 * si * p - 0.5 * co * p, 1e-9);
    EXPECT_NEAR(c.points.back().x, 512000.0 + 39.5 * co * p + 29.5 * si * p, 1e-9);
    EXPECT_NEAR(c.points.back().y, 4123002.0 + 39.5 * si * p - 29.5 * co * p, 1e-9);
    // Heights as stored (float32 at 87 m: 8 micrometres).
    for (const WorldPoint& q : c.points) ASSERT_NEAR(q.z, plane(q.x, q.y), 1e-5) << path;
  }
}

TEST(Raster, AllNodataAndGeographicRastersAreRefused) {
  TempDir t;
  raster::Grid g = plane_grid(0.0);
  for (float& h : g.heights) h = NAN;
  raster::write_geotiff(g, t.file("none.tif"));
  const std::string none = test_detail::load_error(t.file("none.tif"));
  EXPECT_NE(none.find("every one of the raster's 1200 pixels is nodata"), std::string::npos)
      << none;
  g = plane_grid(0.0);
  g.epsg = 4326;
  g.geotransform = {9.1, 1e-6, 0.0, 45.4, 0.0, -1e-6};
  raster::write_geotiff(g, t.file("geo.tif"));
  const std::string geo = test_detail::load_error(t.file("geo.tif"));
  EXPECT_NE(geo.find("degrees, not metres"), std::string::npos) << geo;
  EXPECT_NE(geo.find("gdalwarp -t_srs EPSG:32632"), std::string::npos) << geo;
  test::write_text(t.file("junk.tif"), "not a raster\n");
  const std::string junk = test_detail::load_error(t.file("junk.tif"));
  EXPECT_NE(junk.find("GDAL cannot read it as a raster"), std::string::npos) << junk;
}

TEST(Raster, AnAsciiGridWithoutCrsIsReadAsMetres) {
  TempDir t;
  test::write_text(t.file("g.asc"),
                   "ncols 3\nnrows 2\nxllcorner 500000\nyllcorner 4000000\ncellsize 2\n"
                   "NODATA_value -9999\n1 2 3\n4 -9999 6\n");
  LoadReport rep;
  const WorldCloud c = load_cloud(t.file("g.asc"), &rep);
  ASSERT_EQ(c.points.size(), 5u);
  EXPECT_EQ(rep.crs, "none (coordinates taken as metres)");
  // Row 0 is the top row: y = 4000000 + 2 x 2 - 1.
  EXPECT_DOUBLE_EQ(c.points[0].x, 500001.0);
  EXPECT_DOUBLE_EQ(c.points[0].y, 4000003.0);
  EXPECT_DOUBLE_EQ(c.points[0].z, 1.0);
  EXPECT_DOUBLE_EQ(c.points[3].x, 500001.0);
  EXPECT_DOUBLE_EQ(c.points[3].y, 4000001.0);
  EXPECT_DOUBLE_EQ(c.points[4].z, 6.0);
}

TEST(Lattice, CountsOfCirclesOnAUnitLatticeAreTheGeometrysOwn) {
  // Every point of the plane lies within sqrt(1/2) = 0.707 pixels of a lattice point: a circle
  // a little wider always holds one, a little narrower misses all four corners of a cell when it
  // sits at the cell's centre. Over all positions the mean count is the area in pixels.
  const LatticeCounts wide = lattice_counts(1.0, 0.72, 0.72, 1);
  EXPECT_EQ(wide.fewest, 1);
  EXPECT_EQ(wide.short_share, 0.0);
  EXPECT_NEAR(wide.mean, M_PI * 0.72 * 0.72, 0.03);
  const LatticeCounts narrow = lattice_counts(1.0, 0.69, 0.69, 1);
  EXPECT_EQ(narrow.fewest, 0);
  EXPECT_GT(narrow.short_share, 0.0);
  // A circle of radius one pixel centred on a lattice point: its four neighbours lie on the
  // boundary, not inside (the plane fit's test is strict).
  EXPECT_EQ(lattice_counts(1.0, 1.0, 1.0, 2).fewest, 1);
  // Scale-free: 0.5 m pixels and a 0.36 m circle are the 0.72-pixel circle.
  EXPECT_EQ(lattice_counts(0.5, 0.36, 0.36, 1).fewest, 1);
}

TEST(Lattice, TheScaleForThreePointsIsTheSmallestThatHoldsThem) {
  // The authors' 0.2 x 0.1 m ellipse on a 0.5 m DEM holds at most one height; the factor found
  // holds three everywhere, and one 2 % smaller does not.
  EXPECT_LE(lattice_counts(0.5, 0.2, 0.1, 3).fewest, 1);
  const double s = lattice_scale_for(0.5, 0.2, 0.1, 3);
  EXPECT_GT(s, 3.0);
  EXPECT_GE(lattice_counts(0.5, s * 0.2, s * 0.1, 3).fewest, 3);
  EXPECT_LT(lattice_counts(0.5, 0.98 * s * 0.2, 0.98 * s * 0.1, 3).fewest, 3);
  EXPECT_EQ(lattice_scale_for(0.05, 0.2, 0.1, 3), 1.0);  // 5 cm pixels: 25 per fit
}

}  // namespace
}  // namespace uneven::terrain
