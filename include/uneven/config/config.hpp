#pragma once
/// The resolved configuration of every stage: one struct per section of configs/default.yaml.
///
/// The member defaults here are the documented defaults; configs/default.yaml states the same
/// values with comments (a test keeps the two equal). Each stage takes its own options (the
/// sections it reads, below), built from a Config by one function each; the mapping takes its
/// section (and the limits) directly.
/// Units are SI and radians throughout.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace uneven::config {

/// Car-like robot geometry (bicycle model at the rear axle).
struct VehicleConfig {
  double wheelbase_m = 0.26;          ///< rear to front axle [m]
  double max_steer_rad = 0.5;         ///< |delta| limit [rad]
  double max_steer_rate_radps = 1.5;  ///< |d delta / dt| limit [rad/s]
  double steer_lag_s = 0.05;          ///< first-order steering lag time constant [s]
  /// Height above the ground [m]: surfaces closer than this plus the ellipsoid's z extent over the
  /// same ground count as one (the several-surfaces warning).
  double height_m = 0.3;
};

/// Limits shared by traversability, front end, back end and simulator (one source of truth).
struct LimitsConfig {
  double v_max_mps = 0.5;    ///< body-frame speed limit [m/s]
  double a_lon_mps2 = 5.0;   ///< longitudinal acceleration limit, gravity included [m/s^2]
  double a_lat_mps2 = 10.0;  ///< lateral acceleration limit, gravity included [m/s^2]
  double c_min = 0.8;        ///< minimum cos(inclination): z component of the body normal [-]
  double sigma_max = 0.05;   ///< maximum surface variation on the sigma_scale scale [-]
};

enum class YawLayout { kPeriodic, kReference };
enum class UnknownPolicy { kFree, kOccupied };
/// Where a cloud holds several surfaces over the same ground, the one a plane fit starts on: the
/// point nearest in xy (DESIGN.md 2.1, whichever surface it lies on), or the lowest or highest
/// point within the ellipsoid's smaller xy semi-axis.
enum class SurfaceChoice { kNearest, kLowest, kHighest };

/// Terrain pose mapping construction (DESIGN.md section 2.1) and cloud preprocessing.
struct MappingConfig {
  /// Map area in the cloud's frame, [x_min, x_max, y_min, y_max] [m]; empty = auto: the cloud's
  /// xy extent after cropping, widened to whole cells on the cloud frame's resolution lattice.
  std::optional<std::array<double, 4>> bounds;
  /// Cloud-frame position of the local frame's origin [x, y, z] [m]; empty = auto: the centre
  /// of the cropped cloud's xy extent rounded to 1 m, and its z centre rounded to 10 m.
  std::optional<std::array<double, 3>> origin;
  double xy_resolution = 0.05;                     ///< grid cell edge [m]
  int yaw_cells = 63;                              ///< periodic ring size; resolution 2 pi / N
  YawLayout yaw_layout = YawLayout::kPeriodic;     ///< kReference: 64 cells of 0.1 rad
  std::array<double, 3> ellipsoid{0.2, 0.1, 0.1};  ///< semi-axes in the body frame [m]
  int iterations = 2;                              ///< plane-fit refinements per cell
  double forward_offset_m = 0.12;                  ///< query shift along the heading [m]
  double sigma_scale = 3.0;                        ///< sigma = scale * l0 / (l0 + l1 + l2)
  int min_points = 3;                              ///< fewer points in the ellipsoid = unknown
  UnknownPolicy unknown_policy = UnknownPolicy::kOccupied;  ///< traversability of unknown cells
  SurfaceChoice surface = SurfaceChoice::kNearest;          ///< stacked surfaces: the one fitted
  /// Points outside are dropped before mapping, cloud frame: [x_min, x_max, y_min, y_max, z_min,
  /// z_max] [m]; empty = auto: explicit bounds widened by a plane fit's reach, unbounded in z
  /// (no crop when the bounds are auto too).
  std::optional<std::array<double, 6>> crop_box;
  double voxel_leaf_m = 0.01;  ///< voxel-grid leaf (centroids); 0 disables the filter [m]
  /// LAS clouds: the point classes kept (ASPRS: 2 ground, 3-5 vegetation, 6 building, ...);
  /// empty = all. The cache's identity follows the points kept.
  std::vector<int> las_classes;
  /// Folder of the mapping caches; empty = ${XDG_CACHE_HOME:-$HOME/.cache}/uneven. Not part of
  /// a cache's identity.
  std::string cache_dir;
  /// Cap on the caches in cache_dir [MB]: after a write, the least recently used others are
  /// removed until the folder fits; 0 = no cap.
  double cache_max_mb = 0.0;
  /// Memory for the pose map [MB]: a grid that fits is computed whole and cached as one file; a
  /// larger one (field scale) is computed in tiles as the planner touches them, and the least
  /// recently used tiles beyond this size are dropped from memory (their files stay). Not part
  /// of a cache's identity.
  double memory_mb = 512.0;
  int tile_cells = 8;  ///< tiled maps: a tile's edge in xy cells; not part of the identity
  int tile_yaws = 3;   ///< tiled maps: yaw cells per tile; not part of the identity
};

enum class FrontEndKind { kRrtStar, kInformedRrtStar, kBitStar, kHybridAStar };
enum class OccupancyRule { kYawAware, kAnyYaw };
/// The sampling planners' curves: forward only (Dubins) or forward and reverse (Reeds-Shepp; the
/// path is split at its cusps and each direction is optimised as its own trajectory segment).
enum class StateSpaceKind { kDubins, kReedsShepp };

/// Front end: the initial path (DESIGN.md section 3). Budgets that decide results are counts;
/// the time limit is a safety net that yields a `timeout` outcome.
struct FrontendConfig {
  FrontEndKind planner = FrontEndKind::kRrtStar;
  OccupancyRule occupancy = OccupancyRule::kYawAware;        ///< kAnyYaw: the authors' rule
  StateSpaceKind state_space = StateSpaceKind::kReedsShepp;  ///< OMPL planners only
  double reverse_penalty =
      1.0;  ///< reeds_shepp: cost factor of reverse arc length (1 = shortest path)
  bool require_standstill = true;  ///< every path pose one where the motor holds the robot still (g
                                   ///< |sin vphi_x| <= a_lon)
  std::uint64_t seed = 1;          ///< combined with the pair id: one RNG stream per pair
  int max_iterations = 5000;       ///< sampling planners: iterations before "no path"
  /// Sampling planners: the budget grows with the pair: max(max_iterations, this x the
  /// start-goal distance in metres), so that long pairs on field maps get room [1/m].
  double iterations_per_m = 200.0;
  /// Sampling planners: samples are drawn in the box around start and goal widened by this plus
  /// a quarter of their distance (clipped to the map), not over the whole map [m].
  double sampling_margin_m = 10.0;
  int refine_iterations = 0;   ///< sampling planners: iterations after the first solution
  double time_limit_s = 10.0;  ///< safety net per query, CPU time, per 20 m of pair distance [s]
  double range_m = 5.0;        ///< sampling planners: longest tree edge [m]
  double goal_bias = 0.2;      ///< sampling planners: probability of sampling the goal
  bool direct_curve =
      true;  ///< OMPL planners: the shortest curve start-goal, when valid, is the path
  double endpoint_bias =
      0.2;                  ///< RRT*: probability of a sample on the start's or goal's heading line
  double guide_bias = 0.5;  ///< RRT*: probability of a sample near the xy shortest path
  double guide_min_distance_m = 20.0;  ///< RRT*: the guide is used from this start-goal distance
  double guide_step_m = 0.25;          ///< RRT*: the guide's lattice step [m]
  double guide_width_m = 1.0;          ///< RRT*: standard deviation of samples about it [m]
  double guide_after = 0.02;  ///< RRT*: the guide once this share of the budget found nothing
  /// RRT*: once the guide is computed (guide_after), try a path of curves between poses along
  /// it, with small local trees where they do not reach; the tree goes on only where that finds
  /// no way (issue 32).
  bool guide_chain = true;
  double rewire_factor = 0.1;           ///< RRT*: scales the number of neighbours rewired
  double check_step_cells = 0.25;       ///< motion check step, in mapping.xy_resolution cells
  double turning_radius_factor = 1.2;   ///< front-end turning radius / the vehicle's minimum: room
                                        ///< for a smooth trajectory to follow a Dubins path
  bool simplify = true;                 ///< greedy shortcutting of the path (deterministic)
  int hybrid_heading_bins = 72;         ///< hybrid A*: closed-set heading bins over 2 pi
  double hybrid_cell_m = 0.1;           ///< hybrid A*: closed-set xy cell [m]
  double hybrid_step_m = 0.15;          ///< hybrid A*: primitive arc length [m]
  int hybrid_steer_samples = 5;         ///< hybrid A*: steering angles in [-max, max] (odd)
  double hybrid_shot_distance_m = 2.0;  ///< hybrid A*: try the Dubins shot within this [m]
  int hybrid_max_expansions = 200000;   ///< hybrid A*: node expansions before "no path"
  double hybrid_steer_weight = 0.5;     ///< hybrid A*: cost per metre per radian of steering
  double hybrid_sigma_weight = 10.0;    ///< hybrid A*: cost per metre per unit of sigma
};

enum class BackendDriver { kPhr, kAuglag };
enum class TerrainModel { kFull, kFlat };
enum class RoughnessCost { kSigma, kSigmaSquared };

/// Back end: MINCO trajectory optimisation (DESIGN.md section 4). The first keys shape the
/// initial guess.
struct BackendConfig {
  double piece_length_m = 0.3;       ///< arc length of one x-y polynomial piece [m]
  int yaw_pieces_per_piece = 2;      ///< yaw pieces per x-y piece (Omega = this * M)
  double mean_speed_mps = 0.5;       ///< initial time T0 = time_factor * length / mean_speed
  double time_factor = 1.2;          ///< see mean_speed_mps [-]
  double boundary_speed_mps = 0.05;  ///< speed at start and goal, along the heading [m/s]
  BackendDriver driver = BackendDriver::kPhr;
  TerrainModel terrain_model = TerrainModel::kFull;  ///< kFlat: dynamics as on level ground
  RoughnessCost roughness_cost = RoughnessCost::kSigma;
  int samples_per_piece = 12;      ///< constraint samples K per x-y piece (K + 1 points)
  double weight_jerk = 1.0;        ///< weight of the jerk energy
  double weight_roughness = 10.0;  ///< rho_ter: weight of the roughness integral
  double weight_time = 500.0;      ///< rho_T: weight of the total time [1/s]
  double curvature_delta =
      0.0025;  ///< delta in (w^2 - kmax^2 v^2) / (kmax^2 (v^2 + delta)) [m^2/s^2]
  double constraint_tolerance = 1e-3;  ///< converged when every normalised residual is below
  double phr_rho_init = 1000.0;        ///< PHR: initial penalty
  double phr_rho_growth = 2.0;         ///< PHR: penalty factor per outer iteration
  double phr_rho_max = 10000.0;        ///< PHR: penalty cap
  int max_outer_iterations = 20;       ///< PHR outer iterations
  int inner_max_evaluations = 100;     ///< L-BFGS evaluations per outer iteration (PHR)
  int lbfgs_memory = 16;               ///< L-BFGS stored corrections
  double inner_ftol_rel =
      1e-6;  ///< PHR: L-BFGS stops when the relative change of the objective is below
  int auglag_max_evaluations = 2000;  ///< AUGLAG: total evaluations (PHR's: 20 x 100)
  int dense_refinements = 2;          ///< re-solves with twice the samples after a dense violation
  int stall_refinements = 1;  ///< re-solves of a not-converged segment with twice the pieces
  double time_limit_s = 2.0;  ///< safety net per query, CPU time, per 20 m of path (at least) [s]
};

enum class MpcSolver { kActiveSet, kAdmm, kSlsqp };
enum class PlantKind { kKinematic, kBullet };
enum class TrackingProtocol { kOurs, kAuthors };

/// Tracking benchmark (DESIGN.md section 5, CONTRACT.md section 10): the simulated robot reads
/// `vehicle` and `limits`; these keys set the controller, the integration and the metric.
struct TrackingConfig {
  double sim_dt_s = 0.01;                          ///< control and metric period (100 Hz) [s]
  int sim_substeps = 2;                            ///< integration substeps per period [-]
  double mpc_dt_s = 0.02;                          ///< MPC prediction step [s]
  int mpc_horizon = 30;                            ///< MPC prediction steps [-]
  std::array<double, 3> mpc_q{100.0, 100.0, 2.0};  ///< state error weights (x, y, yaw)
  std::array<double, 2> mpc_r{0.01, 0.01};  ///< input weights (speed, steering), from feed-forward
  std::array<double, 2> mpc_rd{0.01, 100.0};     ///< input change weights (speed, steering)
  double mpc_v_max_mps = 0.8;                    ///< |v| bound of the controller's commands [m/s]
  double mpc_dv_max_mps = 0.2;                   ///< |change of v| per MPC step [m/s]
  double mpc_dsteer_max_rad = 0.03;              ///< |change of steering| per MPC step [rad]
  MpcSolver mpc_solver = MpcSolver::kActiveSet;  ///< constrained QPs: active_set (exact, dual
                                                 ///< active set) | admm (OSQP iteration) | slsqp
  int mpc_max_iterations = 400;   ///< active_set, admm: iterations per control period [-]
  int mpc_max_evaluations = 100;  ///< slsqp: evaluations per control period [-]
  double speed_gain_per_s =
      10.0;                       ///< robot's speed loop: acceleration per m/s of speed error [1/s]
  double settle_s = 1.0;          ///< the metric runs this long after the trajectory ends [s]
  double divergence_m = 1.0;      ///< error beyond this stops the run as tracking_diverged [m]
  double noise_position_m = 0.0;  ///< localisation noise, standard deviation [m]
  double noise_yaw_rad = 0.0;     ///< localisation noise, standard deviation [rad]
  double noise_speed_mps = 0.0;   ///< actuator noise on the speed command, standard deviation [m/s]
  double noise_steer_rad =
      0.0;                 ///< actuator noise on the steering command, standard deviation [rad]
  std::uint64_t seed = 1;  ///< noise stream, combined with the pair id
  /// The robot driven: kinematic (CONTRACT.md 10) | bullet (physics; tracking/plant.hpp).
  PlantKind plant = PlantKind::kKinematic;
  /// ours: the rear axle starts on the reference, error against the reference now; authors: the
  /// model's centre (wheelbase midpoint) starts on the rear-axle start, error against the
  /// reference 0.02 s ahead (their Gazebo evaluation), so figures compare with the paper's.
  TrackingProtocol protocol = TrackingProtocol::kOurs;
  // The bullet plant's robot (the authors' Gazebo model where it has the value).
  double physics_hz = 200.0;         ///< physics steps per second; a multiple of 1 / sim_dt_s [Hz]
  double friction_mu = 1.0;          ///< tyre-ground friction coefficient [-]
  double drive_force_max_n = 800.0;  ///< total drive force limit (4 x 10 N m / 0.05 m) [N]
  double latency_s = 0.01;           ///< command latency, controller to actuators [s]
  double mass_kg = 13.0;             ///< total mass [kg]
  double track_m = 0.18;             ///< distance between left and right wheels [m]
  double wheel_radius_m = 0.05;      ///< [m]
  double suspension_stiffness_npm = 6400.0;  ///< spring rate per wheel [N/m]
  double suspension_damping_ratio = 0.7;     ///< per wheel, of the critical damping [-]
};

/// Batch settings.
struct BenchConfig {
  int jobs = 0;                  ///< worker threads; 0 = the CPUs this process may use
  double pair_timeout_s = 60.0;  ///< safety net per pair (planning + tracking), CPU time [s]
};

/// The planning methods of the benchmark (CONTRACT.md section 13): `proposed` is this project's
/// planner (front end, initial guess, PHR back end); the others are the paper's competitors.
enum class MethodKind { kProposed, kWang, kKrusi, kPutn };

/// Wang et al. (arXiv 2302.03323; ZJU-FAST-Lab/3D2M-planner), reduced to one surface per xy
/// cell (COMPETITORS.md section 2). Defaults are their code's; the robot's limits come from
/// `limits.*`.
struct WangConfig {
  double grid_m = 0.1;          ///< surface (travel-cost) cell edge, their travelmap_resolution [m]
  double voxel_m = 0.2;         ///< their occupancy voxel: the step a surface move may climb and
                                ///< the offset in the travel cost [m]
  double cost_scale = 40.0;     ///< travel cost = scale x (second differences - 2 voxel_m) [-]
  double cost_floor = 100.0;    ///< travel costs below this are 0 [-]
  double cost_cap = 400.0;      ///< and above this are clamped [-]
  double field_radius_m = 2.5;  ///< penalty field: linear decay of a cost over this radius [m]
  double heuristic_factor = 1.001;    ///< A*: weight of the diagonal-distance heuristic [-]
  double astar_field_bias = 10000.0;  ///< A*: f += this x field (f only, not g) [-]
  /// A*: f += this x height [1/m]. Theirs is 100 000 (a preference for the lower of stacked
  /// surfaces); on one surface per cell it floods the low ground first: on mountain, 12 of 50
  /// pairs ended no_path after 1e6 expansions, the rest with paths up to 4 x longer.
  double astar_height_bias = 0.0;
  int astar_max_expansions = 1000000;  ///< A*: expansions before "no path"
  double piece_length_m = 1.0;         ///< traj_parlength: path length per MINCO piece [m]
  double lift_m = 0.4;               ///< waypoints lifted this far above the surface (2 voxels) [m]
  int samples_per_piece = 8;         ///< penalty samples K per piece (trapezoid weights)
  double clearance_m = 1.5;          ///< obstacle penalty where the distance is below this [m]
  double rho_time = 1000.0;          ///< weight of the total duration [1/s]
  double rho_obstacle = 20000.0;     ///< obstacle weight (the terrain term has 0.3 x this)
  double rho_velocity = 1000.0;      ///< (|v|^2 - v_max^2)^3 weight
  double rho_acceleration = 1000.0;  ///< (|a|^2 - a_max^2)^3 weight
  int max_evaluations = 1000;        ///< L-BFGS evaluations (their iteration cap)
  double ftol_rel = 1e-6;            ///< L-BFGS stops at this relative change of the cost [-]
};

enum class SpeedProfile { kNone, kCurvatureLimited };

/// Krüsi et al. (J. Field Robotics 2017; no public code; COMPETITORS.md section 3): a
/// bidirectional RRT, RRT* around its path with the density stopping rule on forward
/// curvature-limited (Dubins) curves, and the offset-graph local optimisation. Untimed, like the
/// original, unless speed_profile adds this tool's curvature-limited profile.
struct KrusiConfig {
  int connect_iterations = 5000;    ///< RRTConnect iterations before no_path
  int max_iterations = 5000;        ///< RRT* iterations at most
  double tube_m = 1.0;              ///< RRT* samples within this distance of the first path [m]
  int density_window = 100;         ///< iterations of the moving average of new vertices
  double density_threshold = 0.05;  ///< RRT* stops below this many new vertices per iteration
  double offset_spacing_m = 0.5;    ///< offset graph: vertex spacing [m]
  int offsets_per_side = 3;         ///< offset graph: candidates left and right of a vertex
  double offset_initial_m = 0.15;   ///< offset graph: candidate spacing, halved per iteration [m]
  int offset_iterations = 5;        ///< offset graph: iterations
  double weight_curvature = 1.0;    ///< offset graph: weight of sum kappa^2 ds [m]
  double weight_roughness = 1.0;    ///< offset graph: weight of sum sigma ds [-]
  SpeedProfile speed_profile = SpeedProfile::kNone;  ///< this tool's addition, to track it
};

/// PUTN, Jian et al. (IROS 2022; jianzhuozhuTHU/putn; COMPETITORS.md section 1): PF-RRT* on the
/// cloud's voxel surface with the plane-fit traversability, the GPR of it along the path, and
/// the NMPC rolled forward along the path. Defaults are their planner node's and MPC.py's.
struct PutnConfig {
  double voxel_m = 0.1;            ///< voxel grid resolution [m]
  double step_size_m = 0.2;        ///< PF-RRT*: longest step [m]
  double h_surf_car_m = 0.4;       ///< nodes lifted this far along the normal [m]
  double neighbor_radius_m = 1.0;  ///< PF-RRT*: rewiring radius (3D) [m]
  double goal_bias = 0.15;         ///< PF-RRT*: probability of sampling the goal
  double goal_threshold_m = 1.0;   ///< PF-RRT*: a node this close may connect to the goal [m]
  /// PF-RRT*: iterations of one call. Theirs: 5 000 or 100 ms, whichever comes first; here a count
  /// decides (CONTRACT.md section 9), and 100 ms is about 700 (mountain, 30 pairs: median 80 ms).
  int iterations_per_call = 700;
  int max_calls = 10;               ///< PF-RRT*: calls before no_path (their max_initial_time 1 s)
  double radius_fit_plane_m = 1.0;  ///< plane fit box half-width [m]
  double w_fit_plane = 0.4, w_flatness = 4000.0, w_slope = 0.4, w_sparsity = 0.4;
  double ratio_min = 0.25, ratio_max = 0.4, conv_thre = 0.1152;
  int gpr_max_points = 400;  ///< GPR: tree nodes nearest the path it is trained on
  int mpc_horizon = 10;      ///< NMPC steps
  double mpc_step_s = 0.2;   ///< NMPC step [s]
  std::array<double, 3> mpc_q{1.2, 1.2, 0.0};  ///< NMPC state weights (x, y, yaw)
  std::array<double, 2> mpc_r{0.2, 0.15};      ///< NMPC control weights (v, steering)
  int mpc_max_evaluations = 80;  ///< NMPC solver evaluations per step (their IPOPT 80)
  double mpc_replan_s = 0.01;    ///< NMPC re-planned this often (their replan_period) [s]
};

struct MethodsConfig {
  WangConfig wang;
  KrusiConfig krusi;
  PutnConfig putn;
};

struct Config {
  MethodKind method = MethodKind::kProposed;  ///< the planning method of every pair
  MethodsConfig methods;
  VehicleConfig vehicle;
  LimitsConfig limits;
  MappingConfig mapping;
  FrontendConfig frontend;
  BackendConfig backend;
  TrackingConfig tracking;
  BenchConfig bench;
  /// Where each key was last set ("file:line" or "--set"), for error messages. Not a parameter.
  std::map<std::string, std::string> sources;
};

/// How far outside the map area a cloud point can still change a cell [m]: the ellipsoid's
/// largest semi-axis plus the forward offset and one cell (the auto crop box's margin).
double plane_fit_reach(const MappingConfig& m);

/// What the front end reads: the vehicle's turning circle and its own section.
struct FrontEndOptions {
  VehicleConfig vehicle;
  FrontendConfig frontend;
};
/// What the back end (optimiser and dense assessment) reads.
struct BackEndOptions {
  VehicleConfig vehicle;
  LimitsConfig limits;
  BackendConfig backend;
};
/// What tracking reads: the robot, the limits it reports against, the contact plane fit's
/// mapping parameters and its own section.
struct TrackingOptions {
  VehicleConfig vehicle;
  LimitsConfig limits;
  MappingConfig mapping;
  TrackingConfig tracking;
};
FrontEndOptions front_end_options(const Config& c);
BackEndOptions back_end_options(const Config& c);
TrackingOptions tracking_options(const Config& c);

/// Number of yaw cells of the layout in force.
int yaw_cell_count(const MappingConfig& m);
/// Yaw cell width [rad].
double yaw_resolution(const MappingConfig& m);
/// Yaw of the lower edge of cell 0 [rad].
double yaw_origin(const MappingConfig& m);

/// Throws InputError naming the key, its value, where it was set and the valid range when a
/// value is out of range or two values contradict each other.
void validate(const Config& c);

}  // namespace uneven::config
