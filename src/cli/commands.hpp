#pragma once
// The subcommands, free of argument parsing: main.cpp parses with CLI11 and calls these.
#include <string>
#include <vector>

namespace uneven::cli {

/// Options every command accepts.
struct CommonOptions {
  std::string config_file;        ///< --config; empty = built-in defaults (configs/default.yaml)
  std::vector<std::string> sets;  ///< --set KEY=VALUE, in order
};

struct MapOptions {
  std::string terrain;  ///< cloud (.pcd/.ply) or scenario (.yaml)
  std::string cache;
  bool rebuild = false, no_rebuild = false;
  int jobs = -1;  ///< -1: bench.jobs from the configuration
  std::string query, out;
  std::string export_ply;
  double yaw = 0.0;
  bool prebuild_tiles = false;  ///< a tiled map: compute every tile file now
};

struct SceneOptions {
  std::string kind = "hills";
  unsigned long long seed = 1;
  double size_m = 10.5, density = 400.0, tilt_rad = 0.0;
  std::string origin;       ///< "X,Y,Z": shift into a georeferenced frame (doubles written)
  double rotate_rad = 0.0;  ///< rotation about the scene centre before the shift
  int epsg = 0;             ///< GeoTIFF output: its CRS (0 = none)
  std::string out;
  bool ascii = false;
};

struct TileOptions {
  std::string terrain;
  std::string tiles = "2,2";  ///< "NX,NY"
  std::string origin;         ///< "X,Y,Z"
  double rotate_rad = 0.0;
  std::string out;
  bool ascii = false;
};

struct PlanOptions {
  std::string scenario;
  int pair = -1;
  std::string start, goal;  ///< "X,Y,YAW"
  std::string out;
};

struct TrackOptions {
  std::string scenario;
  std::string trajectory;
  std::string out;
};

struct CacheOptions {
  std::string dir;              ///< --dir; empty: mapping.cache_dir, else the default folder
  double older_than_days = -1;  ///< clean: remove caches unused for longer [days]
  bool all = false;             ///< clean: remove every cache
};

/// Each returns the process exit status (0 ok, 1 run failed, 2 input error) or throws
/// InputError / RunError, which main maps to 2 / 1.
int run_map(const CommonOptions& common, const MapOptions& options);
int run_scene_generate(const CommonOptions& common, const SceneOptions& options);
int run_scene_tile(const CommonOptions& common, const TileOptions& options);
int run_plan(const CommonOptions& common, const PlanOptions& options);
int run_track(const CommonOptions& common, const TrackOptions& options);
int run_cache_list(const CommonOptions& common, const CacheOptions& options);
int run_cache_clean(const CommonOptions& common, const CacheOptions& options);

}  // namespace uneven::cli
