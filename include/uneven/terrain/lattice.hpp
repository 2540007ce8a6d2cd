#pragma once
/// How many heights a plane-fit ellipse holds on a raster's pixel lattice. A DEM gives one
/// height per pixel centre, on a regular lattice: the count in an ellipse is not a Poisson draw
/// (as for a scanned cloud) but a function of where the ellipse sits and how it is turned, with a
/// hard minimum. The density warnings for rasters use these counts.

namespace uneven::terrain {

/// Over ellipse centres and headings sampled evenly across one lattice period (square pixels of
/// edge `pixel_m`; semi-axes `a`, `b` in metres; a point counts when strictly inside, as in the
/// plane fit): the fewest, the most and the mean lattice points, and the share of positions holding
/// fewer than `min_points`.
struct LatticeCounts {
  int fewest = 0;
  int most = 0;
  double mean = 0.0;
  double short_share = 0.0;
};
LatticeCounts lattice_counts(double pixel_m, double a, double b, int min_points);

/// The smallest factor s >= 1 (to 0.01) such that the ellipse of semi-axes s a, s b holds at
/// least `min_points` lattice points wherever it sits and however it is turned.
double lattice_scale_for(double pixel_m, double a, double b, int min_points);

}  // namespace uneven::terrain
