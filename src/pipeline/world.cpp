#include "uneven/pipeline/world.hpp"

#include <cmath>
#include <cstdio>
#include <unordered_set>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/mapping/components.hpp"
#include "uneven/terrain/lattice.hpp"

namespace uneven::pipeline {

World::World(const std::string& terrain_path, const config::Config& config,
             const WorldOptions& options)
    : terrain_path_(terrain_path), mapping_(config.mapping) {
  mapping::ObtainOptions oo;
  oo.cache_path = options.cache_path;
  oo.rebuild = options.rebuild;
  oo.no_rebuild = options.no_rebuild;
  oo.jobs = options.jobs;
  oo.progress = options.progress;
  std::vector<Point3> points;
  mapping::ObtainedMap obtained =
      mapping::obtain_terrain(terrain_path, config.mapping, oo, &report_, &points);
  if (obtained.tiled)
    map_ = std::make_unique<mapping::TerrainMap>(std::move(*obtained.tiled), config.limits,
                                                 config.mapping.unknown_policy);
  else
    map_ = std::make_unique<mapping::TerrainMap>(std::move(obtained.whole), config.limits,
                                                 config.mapping.unknown_policy);
  ground_ = std::make_unique<tracking::Ground>(points, config.mapping);

  // Density over the blocks that hold points, so that a cloud covering part of its map is not
  // taken for a thin one; blocks of a few ellipsoids hold enough points to count even a sparse
  // cloud (cells of 5 cm would hold one point each).
  const mapping::GridSpec& g = map_->spec();
  const double block =
      std::max(0.5, 4.0 * std::max(config.mapping.ellipsoid[0], config.mapping.ellipsoid[1]));
  const auto bx = static_cast<std::int64_t>(std::ceil((g.x_max() - g.x_min) / block));
  std::unordered_set<std::int64_t> blocks_with_points;
  std::size_t inside = 0;
  for (const Point3& p : points) {
    if (!g.contains(p.x, p.y)) continue;
    ++inside;
    const auto ix = static_cast<std::int64_t>((p.x - g.x_min) / block);
    const auto iy = static_cast<std::int64_t>((p.y - g.y_min) / block);
    blocks_with_points.insert(iy * bx + ix);
  }
  // Blocks on the map's border are cut by it: their area is what lies inside.
  double covered_area = 0.0;
  for (const std::int64_t b : blocks_with_points) {
    const double x0 = g.x_min + static_cast<double>(b % bx) * block;
    const double y0 = g.y_min + static_cast<double>(b / bx) * block;
    covered_area += (std::min(x0 + block, g.x_max()) - x0) * (std::min(y0 + block, g.y_max()) - y0);
  }
  coverage_.density_per_m2 = covered_area > 0.0 ? static_cast<double>(inside) / covered_area : 0.0;
  fractions_ = map_->fractions();  // estimated on a tiled map: a fit per sampled xy cell
  coverage_.ground_share = fractions_.ground_columns;
  coverage_.points_per_fit =
      coverage_.density_per_m2 * kPi * config.mapping.ellipsoid[0] * config.mapping.ellipsoid[1];
  // Against the whole cloud unless the user cropped it: an automatic crop box only drops what the
  // chosen map area cannot use.
  const Extent3& e = report_.frame.crop_auto ? report_.cloud_extent : report_.cropped_extent;
  const double cloud_area = std::max(1e-12, e.size(0) * e.size(1));
  coverage_.map_share_of_cloud = (g.x_max() - g.x_min) * (g.y_max() - g.y_min) / cloud_area;

  // Two surfaces closer than the robot plus the ellipsoid's height are one to a plane fit.
  height_m_ = config.vehicle.height_m;
  const auto& e3 = config.mapping.ellipsoid;
  layers_ = terrain::find_surface_layers(
      points, {g.x_min, g.x_max(), g.y_min, g.y_max()},
      std::max(config.mapping.xy_resolution, 2.0 * std::min(e3[0], e3[1])),
      config.vehicle.height_m + 2.0 * e3[2]);
}

std::vector<std::string> World::describe() const {
  const mapping::ObtainReport& rep = report_;
  const TerrainFrame& f = frame();
  const mapping::GridSpec& g = map_->spec();
  const auto& fr = fractions_;
  std::vector<std::string> lines;
  lines.push_back(
      printf_text("terrain      %s (%s, %zu points, %zu inside the crop box, %zu used "
                  "after the voxel grid)",
                  terrain_path_.c_str(), rep.terrain_format.c_str(), rep.points_in_file,
                  rep.points_cropped, rep.points_used));
  if (!rep.terrain_crs.empty()) lines.push_back("crs          " + rep.terrain_crs);
  lines.push_back("cloud        " + rep.cloud_extent.text() + ", " +
                  printf_text("%.0f points/m^2 where it has points (about %.0f per plane fit)",
                              coverage_.density_per_m2, coverage_.points_per_fit));
  lines.push_back("map          " + area_text(f.bounds) + " m" +
                  (f.bounds_auto ? " (auto: the cloud's extent)" : "") + ", origin [" +
                  format_double(f.origin[0]) + ", " + format_double(f.origin[1]) + ", " +
                  format_double(f.origin[2]) + "]" + (f.origin_auto ? " (auto)" : ""));
  lines.push_back(printf_text("grid         %d x %d x %d = %lld cells, %g m, yaw %s %.4f rad", g.nx,
                              g.ny, g.nyaw, static_cast<long long>(g.cell_count()), g.xy_resolution,
                              g.yaw_periodic ? "ring" : "reference layout", g.yaw_resolution));
  if (rep.tiled)
    lines.push_back(printf_text(
        "tiled        %.0f MB as a whole grid > mapping.memory_mb %g: cells fitted as the "
        "planner reads them, in tiles of %d x %d xy x %d yaw cells (%d x %d x %d); %zu chunk "
        "files of saved tiles",
        static_cast<double>(g.cell_count()) * (sizeof(mapping::CellValue) + 2) / 1048576.0,
        mapping_.memory_mb, rep.tile_cells, rep.tile_cells, rep.tile_yaws, map_->tiles()->tiles_x(),
        map_->tiles()->tiles_y(), map_->tiles()->yaw_bands(), rep.tiles_on_disk));
  else if (rep.built)
    lines.push_back(printf_text("built        %.3f s on %d threads, cache written in %.3f s",
                                rep.build_seconds, rep.threads, rep.write_seconds));
  else
    lines.push_back(
        printf_text("loaded       cache validated and loaded in %.3f s", rep.load_seconds));
  lines.push_back(
      printf_text("cloud time   loaded, preprocessed and hashed in %.3f s", rep.cloud_seconds));
  lines.push_back(printf_text(
      "coverage     %.1f%% of the xy cells have ground; cells free %.1f%%, blocked %.1f%%, "
      "unknown %.1f%% (%.1f%% on scanned ground; counted as %s); xy cells free at every yaw "
      "%.1f%%%s",
      100 * coverage_.ground_share, 100 * fr.free, 100 * fr.blocked, 100 * fr.unknown,
      100 * fr.unknown_on_ground,
      mapping_.unknown_policy == config::UnknownPolicy::kFree ? "free" : "blocked",
      100 * fr.free_columns,
      fr.sampled_columns > 0 ? printf_text(" (estimated from %lld xy cells)",
                                           static_cast<long long>(fr.sampled_columns))
                                   .c_str()
                             : ""));
  lines.push_back((rep.tiled ? "tile folder  " : "cache        ") + rep.cache_path + " (identity " +
                  rep.identity + ")");
  return lines;
}

std::vector<std::string> World::warnings() const {
  std::vector<std::string> w;
  const TerrainFrame& f = frame();
  const std::string where = terrain_path_ + ": ";
  const int min_points = std::max(1, mapping_.min_points);
  const double lambda = coverage_.points_per_fit;
  // A raster's heights sit on its pixel lattice, one per pixel, unless the voxel grid merges
  // them: the count in a fit is then the lattice's, with a hard minimum, not a Poisson draw.
  // Past 64 pixels per fit every fit holds plenty (and counting them would cost).
  const double pixel = report_.terrain_pixel_m;
  const auto& e3 = mapping_.ellipsoid;
  const bool lattice = pixel > 0.0 && mapping_.voxel_leaf_m * std::sqrt(2.0) < pixel &&
                       kPi * e3[0] * e3[1] < 64.0 * pixel * pixel;
  const terrain::LatticeCounts on_lattice =
      lattice ? terrain::lattice_counts(pixel, e3[0], e3[1], min_points) : terrain::LatticeCounts{};
  const bool coarse_raster = lattice && on_lattice.short_share > 0.005;
  if (coverage_.ground_share < 0.5)
    w.push_back(
        where +
        printf_text("only %.0f%% of the map's xy cells have ground under a plane "
                    "fit (map ",
                    100 * coverage_.ground_share) +
        area_text(f.bounds) + ", " + (pixel > 0.0 ? "raster " : "cloud ") +
        report_.cropped_extent.text() + "); the rest is unknown ground (mapping.unknown_policy). " +
        (!f.bounds_auto  ? "Set mapping.bounds to the scanned area, or auto"
         : coarse_raster ? "The raster's pixels are too coarse for the plane-fit ellipsoid (below)"
         : pixel > 0.0   ? "The raster is nodata over much of its extent"
                         : "The cloud covers its extent sparsely or in patches"));
  if (coarse_raster) {
    const double s = terrain::lattice_scale_for(pixel, e3[0], e3[1], min_points);
    // Rounded up to the millimetre: a larger ellipse holds at least as many heights.
    const double a = std::ceil(s * e3[0] * 1000.0) / 1000.0;
    const double b = std::ceil(s * e3[1] * 1000.0) / 1000.0;
    w.push_back(
        where +
        printf_text(
            "the raster has one height per %g m pixel: a plane-fit ellipsoid of "
            "mapping.ellipsoid %g x %g m holds %d to %d of them, %.2f on average (on level "
            "ground), so %.0f%% of the fits hold fewer than mapping.min_points = %d and make "
            "unknown cells (%.0f%% of the map's xy cells have ground). Set mapping.ellipsoid "
            "to at least [%g, %g, %g] (semi-axes of %.2f x %.2f pixels) for %d heights in every "
            "fit, or use a finer elevation model; mapping.voxel_leaf_m cannot add heights",
            pixel, e3[0], e3[1], on_lattice.fewest, on_lattice.most, on_lattice.mean,
            100 * on_lattice.short_share, mapping_.min_points, 100 * coverage_.ground_share, a, b,
            e3[2], a / pixel, b / pixel, min_points));
  }
  // Points of a scan fall in an ellipsoid about as a Poisson count: the share of fits with fewer
  // than min_points is what turns into unknown cells scattered over scanned ground (obstacles
  // under the occupied policy). Warn above one fit in 200.
  double term = std::exp(-lambda), short_share = 0.0;
  for (int j = 0; j < min_points; ++j) {
    short_share += term;
    term *= lambda / (j + 1);
  }
  if (!lattice && short_share > 0.005)
    w.push_back(
        where +
        printf_text(
            "the cloud has %.0f points/m^2 after the voxel grid: about %.1f points per "
            "plane-fit ellipsoid (mapping.ellipsoid %g x %g m), so about %.1f%% of the fits on "
            "scanned ground hold fewer than mapping.min_points = %d and make unknown cells "
            "(%.1f%% of the cells there, %s)%s. Enlarge mapping.ellipsoid, lower "
            "mapping.voxel_leaf_m or use a denser cloud",
            coverage_.density_per_m2, lambda, mapping_.ellipsoid[0], mapping_.ellipsoid[1],
            100 * short_share, mapping_.min_points, 100 * fractions_.unknown_on_ground,
            fractions_.sampled_columns > 0 ? "estimated" : "counted",
            mapping_.unknown_policy == config::UnknownPolicy::kOccupied
                ? "; with mapping.unknown_policy occupied they are obstacles scattered over "
                  "open ground, where long paths fail or spend the front end's whole budget"
                : ""));
  // Above 1 % of the cells: a bridge, a ramp over a floor, an overhang or stacked floors, not
  // the odd stray point above the ground.
  const terrain::SurfaceLayers& sl = layers_;
  if (sl.share() > 0.01) {
    const char* rule =
        mapping_.surface == config::SurfaceChoice::kNearest
            ? "the surface of the cloud point nearest in xy to each pose (mapping.surface: "
              "nearest, as the authors), which can change from pose to pose where surfaces "
              "overlap; mapping.surface: lowest or highest keeps to one"
        : mapping_.surface == config::SurfaceChoice::kLowest
            ? "the lowest surface under each pose (mapping.surface: lowest)"
            : "the highest surface under each pose (mapping.surface: highest)";
    const auto& o = f.origin;
    w.push_back(
        where +
        printf_text("%.1f%% of the %g m xy cells with points (%zu of %zu) hold two or more "
                    "surfaces more than %g m apart (vehicle.height_m %g + the ellipsoid's z "
                    "extent %g m): the lowest at z [%.2f, %.2f] m, the highest at z [%.2f, "
                    "%.2f] m, over x [%.2f, %.2f], y [%.2f, %.2f] (cloud frame). The mapping "
                    "fits one surface per pose: %s",
                    100 * sl.share(), sl.cell_m, sl.cells_layered, sl.cells_with_points, sl.gap_m,
                    height_m_, sl.gap_m - height_m_, sl.lowest_z[0] + o[2], sl.lowest_z[1] + o[2],
                    sl.highest_z[0] + o[2], sl.highest_z[1] + o[2], sl.box[0] + o[0],
                    sl.box[1] + o[0], sl.box[2] + o[1], sl.box[3] + o[1], rule));
  }
  if (!f.bounds_auto && coverage_.map_share_of_cloud < 0.5)
    w.push_back(where +
                printf_text("the map covers %.0f%% of the cloud's xy extent (map ",
                            100 * coverage_.map_share_of_cloud) +
                area_text(f.bounds) + ", cloud " +
                (f.crop_auto ? report_.cloud_extent : report_.cropped_extent).text() +
                "); set mapping.bounds: auto to map all of it");
  return w;
}

std::unique_ptr<frontend::FrontEnd> World::make_front_end(const config::Config& config) const {
  return frontend::make_front_end(config::front_end_options(config), *map_);
}

std::unique_ptr<methods::Method> World::make_method(const config::Config& config) const {
  return methods::make_method(config, *map_, &ground_->index());
}

std::string World::outside_map(double x, double y) const {
  return "(" + format_double(x) + ", " + format_double(y) + ") is outside the map " +
         area_text(frame().bounds) + " (the cloud spans " + report_.cropped_extent.text() + ")";
}

std::vector<PosePair> scenario_pairs(const config::Scenario& sc, const World& world) {
  const TerrainFrame& frame = world.frame();
  std::vector<PosePair> pairs;
  switch (sc.pairs.kind) {
    case config::PairSource::Kind::kRandom:
      pairs = mapping::draw_random_pairs(world.map(), sc.pairs.count, sc.pairs.seed,
                                         sc.pairs.min_distance_m, sc.path);
      for (PosePair& p : pairs) p = frame.to_world(p);
      break;
    case config::PairSource::Kind::kList:
    case config::PairSource::Kind::kFile: {
      pairs = sc.pairs.list;
      const std::string source =
          sc.pairs.kind == config::PairSource::Kind::kFile ? sc.pairs.file : sc.path;
      for (const PosePair& p : pairs)
        for (const auto& [name, q] :
             {std::pair<const char*, Pose2>{"start", p.start}, {"goal", p.goal}})
          if (!frame.contains_world(q.x, q.y))
            throw InputError(source + ": pair " + std::to_string(p.id) + ": " + name + " (" +
                             format_double(q.x) + ", " + format_double(q.y) +
                             ") is outside the map " + area_text(frame.bounds) +
                             " (the cloud spans " + world.report().cropped_extent.text() + ")");
      break;
    }
    case config::PairSource::Kind::kNone:
      throw InputError(sc.path + ": the scenario has no pairs (add pairs: list, file or random)");
  }
  if (pairs.empty()) throw InputError(sc.path + ": the scenario's pair list is empty");
  return pairs;
}

}  // namespace uneven::pipeline
