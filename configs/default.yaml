# uneven default configuration: every parameter of every stage that is built, with its meaning,
# unit and default. The built-in defaults equal this file (a test keeps them equal); pass another
# base with --config, override single keys with --set section.key=value.
# Same limits as configs/reference.yaml (the paper authors' settings), with the documented fixes:
# a periodic yaw ring, unknown ground treated as occupied, at least 3 points per plane fit.

vehicle:
  wheelbase_m: 0.26            # rear to front axle [m]
  max_steer_rad: 0.5           # steering angle limit |delta| [rad]; min turning radius L/tan = 0.476 m
  max_steer_rate_radps: 1.5    # steering rate limit [rad/s] (simulator)
  steer_lag_s: 0.05            # first-order steering lag time constant [s] (simulator)
  height_m: 0.3                # height above the ground [m]: surfaces farther apart than this plus 2 x mapping.ellipsoid z over the same ground are several (a warning)

limits:                        # one source of truth: traversability, planner and simulator
  v_max_mps: 0.5               # body-frame speed limit [m/s]
  a_lon_mps2: 5                # longitudinal acceleration limit, gravity included [m/s^2]
  a_lat_mps2: 10               # lateral acceleration limit, gravity included [m/s^2]
  c_min: 0.8                   # minimum cos(inclination) = z of the body normal [-]
  sigma_max: 0.05              # maximum surface variation, on the mapping.sigma_scale scale [-]

mapping:
  bounds: auto                 # map area [x_min, x_max, y_min, y_max] in the cloud's frame [m], whole cells; auto = the cloud's xy extent after cropping
  origin: auto                 # local frame origin [x, y, z] in the cloud's frame [m]; auto = xy centre of the cloud rounded to 1 m, z centre rounded to 10 m
  xy_resolution: 0.05          # grid cell edge [m]
  yaw_cells: 63                # periodic yaw ring of N cells, resolution 2 pi / N [rad]
  yaw_layout: periodic         # periodic | reference (the authors' 64 cells of 0.1 rad over 2 pi + 0.05)
  ellipsoid: [0.2, 0.1, 0.1]   # plane-fit ellipsoid semi-axes along x_b, y_b, z_b [m]
  iterations: 2                # plane-fit refinements per cell [-]
  forward_offset_m: 0.12       # query point shift from the rear axle along the heading [m]
  sigma_scale: 3               # sigma = scale * l0 / (l0 + l1 + l2); 3 maps it onto [0, 1] [-]
  min_points: 3                # fewer points in the ellipsoid = unknown ground [-]
  unknown_policy: occupied     # free | occupied: traversability of unknown ground
  surface: nearest             # nearest | lowest | highest: where the cloud has several surfaces over the same ground, the one a plane fit starts on (nearest = the point nearest in xy, as the authors)
  crop_box: auto               # keep points inside [x0, x1, y0, y1, z0, z1] in the cloud's frame [m]; auto = the bounds plus a plane fit's reach, any z (no crop with auto bounds)
  voxel_leaf_m: 0.01           # voxel-grid leaf (centroids); 0 disables the filter [m]
  las_classes: all             # LAS clouds: the point classes kept, e.g. [2] = ground only (ASPRS codes 0-255); all = every point
  cache_dir: ""                # folder of the mapping caches; "" = ${XDG_CACHE_HOME:-~/.cache}/uneven
  cache_max_mb: 0              # cap on that folder [MB]: least recently used caches go first; 0 = no cap
  memory_mb: 512               # pose map memory [MB]: a grid that fits is built whole (one cache file); a larger one is computed cell by cell on demand, in tiles kept within it (least recently used leave)
  tile_cells: 8                # tiled maps: tile edge in xy cells [-]
  tile_yaws: 3                 # tiled maps: yaw cells per tile [-]

frontend:                      # the initial path (DESIGN.md section 3)
  planner: rrtstar             # rrtstar | informed_rrtstar | bitstar (OMPL, Dubins curves) | hybrid_astar
  occupancy: yaw_aware         # yaw_aware: check the cell of each pose | any_yaw: the authors' xy rule
  state_space: reeds_shepp     # OMPL planners: reeds_shepp (forward and reverse, split at cusps; measured best) | dubins (forward-only robots; hybrid_astar needs it)
  reverse_penalty: 1.0         # reeds_shepp: reverse arc length counts this many times in the path cost (1 = shortest) [-]
  require_standstill: true     # every pose of the path one where the motor can hold the robot still: g |sin pitch| <= limits.a_lon_mps2
  seed: 1                      # combined with the pair id: each pair has its own RNG stream [-]
  max_iterations: 5000         # sampling planners: iterations before giving up (no_path) [-]
  iterations_per_m: 200        # sampling planners: the budget is max(max_iterations, this x start-goal distance) [1/m]
  sampling_margin_m: 10        # sampling planners: samples in the start-goal box widened by this + distance / 4, clipped to the map [m]
  refine_iterations: 0         # sampling planners: further iterations after the first solution (README: they do not pay off) [-]
  time_limit_s: 10.0           # safety net per query in CPU time (the iteration budgets decide), per 20 m of start-goal distance beyond 20 m; a timeout [s]
  range_m: 5.0                 # sampling planners: longest tree edge [m]; long edges reach the exact goal pose
  goal_bias: 0.2               # sampling planners: probability of sampling the goal [-]
  direct_curve: true           # OMPL planners: when the shortest curve from start to goal is valid, it is the path (no tree) [-]
  endpoint_bias: 0.2           # RRT*: probability of sampling a pose on the start's or goal's heading line (3 turning radii) [-]
  guide_bias: 0.5              # RRT*: probability of sampling near the xy guide (an A* over poses valid on their own cell along each move, kept off walls; else over cells free at some heading), once it is computed [-]
  guide_min_distance_m: 20     # RRT*: the guide is computed from this start-goal distance on [m]
  guide_step_m: 0.25           # RRT*: lattice step of the guide's A* [m]
  guide_width_m: 1.0           # RRT*: standard deviation of the guided samples across the path [m]
  guide_after: 0.02            # RRT*: compute the guide once this share of the iteration budget went without a solution (0: before the tree grows) [-]
  guide_chain: true            # RRT*: once the guide is computed, join poses along it by valid curves (small local trees where they do not reach); the tree goes on only where that finds no way [-]
  rewire_factor: 0.1           # RRT*: scales the neighbours considered for rewiring (OMPL: k = 58 x this x ln n) [-]
  check_step_cells: 0.25       # motion validity step, in grid cells (0.25 x 0.05 m = 1.25 cm) [-]
  turning_radius_factor: 1.2   # front-end turning radius / the minimum L / tan(max steer): room for a smooth trajectory [-]
  simplify: true               # deterministic greedy shortcutting of the found path
  hybrid_heading_bins: 72      # hybrid A*: closed-set heading bins over 2 pi (authors: 2) [-]
  hybrid_cell_m: 0.1           # hybrid A*: closed-set xy cell [m]
  hybrid_step_m: 0.15          # hybrid A*: arc length of one motion primitive [m]
  hybrid_steer_samples: 5      # hybrid A*: steering angles spread over [-max, max], odd [-]
  hybrid_shot_distance_m: 2.0  # hybrid A*: try an analytic Dubins shot to the goal within this [m]
  hybrid_max_expansions: 200000  # hybrid A*: node expansions before giving up (no_path) [-]
  hybrid_steer_weight: 0.5     # hybrid A*: extra cost per metre and radian of steering [1/rad]
  hybrid_sigma_weight: 10      # hybrid A*: extra cost per metre and unit of sigma [-]

backend:                       # trajectory optimisation (DESIGN.md section 4)
  piece_length_m: 0.3          # arc length of one x-y quintic piece of the initial guess [m]
  yaw_pieces_per_piece: 2      # yaw pieces per x-y piece (Omega = 2 M) [-]
  mean_speed_mps: 0.5          # initial total time = time_factor * length / mean_speed [m/s]
  time_factor: 1.2             # see mean_speed_mps [-]
  boundary_speed_mps: 0.05     # start and goal speed along the heading [m/s]
  driver: phr                  # phr: PHR outer loop around NLopt L-BFGS | auglag: NLopt AUGLAG + L-BFGS
  terrain_model: full          # full: terrain-coupled dynamics | flat: as if level (traversability kept)
  roughness_cost: sigma        # sigma (paper) | sigma_squared (authors' code)
  samples_per_piece: 12        # constraint samples K per x-y piece (authors: 16; see README) [-]
  weight_jerk: 1               # weight of the jerk energy [-]
  weight_roughness: 10         # rho_ter: weight of the roughness integral [1/s]
  weight_time: 500             # rho_T: weight of the total time [1/s]
  curvature_delta: 0.0025      # delta in (w^2 - kmax^2 v^2) / (kmax^2 (v^2 + delta)) <= 0 [m^2/s^2]
  constraint_tolerance: 0.001  # converged when every normalised constraint residual is below [-]
  phr_rho_init: 1000           # PHR: initial penalty (authors: 1; measured faster, README) [-]
  phr_rho_growth: 2            # PHR: penalty factor per outer iteration [-]
  phr_rho_max: 10000           # PHR: penalty cap (authors: 1000) [-]
  max_outer_iterations: 20     # PHR: outer iterations (authors: 10) [-]
  inner_max_evaluations: 100   # PHR: L-BFGS evaluations per outer iteration [-]
  lbfgs_memory: 16             # L-BFGS stored corrections [-]
  inner_ftol_rel: 1.0e-6       # PHR: L-BFGS stops when the objective changes by less than this, relatively [-]
  auglag_max_evaluations: 2000 # AUGLAG: total evaluations (PHR's budget: 20 x 100) [-]
  dense_refinements: 2         # re-solve with twice the samples when a limit is exceeded between them [-]
  stall_refinements: 1         # re-solve a segment that ends not converged with twice the x-y and yaw pieces, from its result [-]
  time_limit_s: 2.0            # safety net per query in CPU time, per 20 m of path beyond 20 m; exceeding it is a timeout [s]

tracking:                      # simulated robot and MPC controller (DESIGN.md 5, CONTRACT.md 10)
  sim_dt_s: 0.01               # control and metric period: 100 Hz [s]
  sim_substeps: 2              # integration substeps per control period [-]
  mpc_dt_s: 0.02               # MPC prediction step (authors) [s]
  mpc_horizon: 30              # MPC prediction steps (authors) [-]
  mpc_q: [100, 100, 2]         # state error weights x, y, yaw (authors) [-]
  mpc_r: [0.01, 0.01]          # weights of speed and steering deviation from the feed-forward [-]
  mpc_rd: [0.01, 100]          # weights of speed and steering change per step (authors) [-]
  mpc_v_max_mps: 0.8           # |v| bound of the commands (authors); the robot clamps at limits.v_max_mps [m/s]
  mpc_dv_max_mps: 0.2          # |change of speed| per MPC step (authors) [m/s]
  mpc_dsteer_max_rad: 0.03     # |change of steering| per MPC step (authors) [rad]
  mpc_solver: active_set       # QPs with active bounds: active_set (exact) | admm (OSQP iteration, 1e-5) | slsqp (NLopt; slower) [-]
  mpc_max_iterations: 400      # active_set, admm: iterations per control period [-]
  mpc_max_evaluations: 100     # slsqp: evaluations per control period [-]
  speed_gain_per_s: 10         # robot's speed loop gain [1/s]
  settle_s: 1.0                # the error is measured this long after the trajectory ends [s]
  divergence_m: 1.0            # error beyond this stops the run: tracking_diverged [m]
  noise_position_m: 0          # localisation noise, standard deviation [m]
  noise_yaw_rad: 0             # localisation noise, standard deviation [rad]
  noise_speed_mps: 0           # actuator noise on the speed command, standard deviation [m/s]
  noise_steer_rad: 0           # actuator noise on the steering command, standard deviation [rad]
  seed: 1                      # noise stream, mixed with the pair id [-]
  plant: kinematic             # the robot driven: kinematic (CONTRACT.md 10) | bullet (physics, README "Tracking") [-]
  protocol: ours               # ours (rear axle on the start, error now) | authors (model centre on the start, error 0.02 s ahead) [-]
  physics_hz: 200              # bullet: physics steps per second, a multiple of 1 / sim_dt_s [Hz]
  friction_mu: 1.0             # bullet: tyre-ground friction coefficient [-]
  drive_force_max_n: 800       # bullet: total drive force (authors' model: 4 wheels x 10 N m / 0.05 m) [N]
  latency_s: 0.01              # bullet: command latency: one control period (the MPC tolerates < 0.025, README) [s]
  mass_kg: 13                  # bullet: total mass (authors' model) [kg]
  track_m: 0.18                # bullet: left-right wheel distance (authors' model) [m]
  wheel_radius_m: 0.05         # bullet: wheel radius (authors' model) [m]
  suspension_stiffness_npm: 6400  # bullet: spring rate per wheel (5 mm static sag) [N/m]
  suspension_damping_ratio: 0.7   # bullet: damping per wheel, share of critical [-]

bench:
  jobs: 0                      # worker threads for mapping and batches; 0 = the CPUs this process may use (affinity, SLURM_CPUS_PER_TASK) [-]
  pair_timeout_s: 60           # safety net per pair in CPU time: planning and tracking [s]

# The planning method of every pair (CONTRACT.md section 13): proposed (this project's planner:
# the front end, initial guess and back end above) | wang (Wang et al. 2023, methods.wang below)
# | krusi (Krüsi et al. 2017, methods.krusi below) | putn (Jian et al. 2022, methods.putn below).
# Every method's output goes through the same dense check, curvature definition and tracking.
method: proposed

methods:
  wang:                        # Wang et al. (3D2M-planner), one surface per xy cell; their code's defaults
    grid_m: 0.1                # surface cell edge (their travelmap_resolution) [m]
    voxel_m: 0.2               # their occupancy voxel: the largest step between neighbouring cells, and the travel cost's offset [m]
    cost_scale: 40             # travel cost = scale x (|2nd difference along x| + |along y| - 2 voxel_m) [-]
    cost_floor: 100            # travel costs below this are 0 [-]
    cost_cap: 400              # travel costs above this are clamped [-]
    field_radius_m: 2.5        # penalty field: each cost decays linearly to 0 over this radius [m]
    heuristic_factor: 1.001    # A*: weight of the diagonal-distance heuristic [-]
    astar_field_bias: 10000    # A*: f += this x penalty field (added to f only, not g) [-]
    astar_height_bias: 0       # A*: f += this x height [1/m]; theirs 100000 prefers the lower of stacked surfaces and, on one surface per cell, floods low ground first (results/README.md)
    astar_max_expansions: 1000000   # A*: node expansions before no_path
    piece_length_m: 1          # traj_parlength: path length per MINCO piece [m]
    lift_m: 0.4                # waypoints lifted this far above the surface (2 voxels) [m]
    samples_per_piece: 8       # penalty samples per piece, trapezoid weights
    clearance_m: 1.5           # obstacle penalty (clearance - distance)^3 below this distance [m]
    rho_time: 1000             # weight of the total duration [1/s]
    rho_obstacle: 20000        # obstacle weight; the terrain term has 0.3 x this
    rho_velocity: 1000         # weight of (|v|^2 - limits.v_max_mps^2)^3 where positive
    rho_acceleration: 1000     # weight of (|a|^2 - limits.a_lon_mps2^2)^3 where positive
    max_evaluations: 1000      # L-BFGS evaluations (their iteration cap)
    ftol_rel: 1.0e-6           # L-BFGS stops at this relative change of the cost [-]
  krusi:                       # Krüsi et al. (no public code): RRTConnect, RRT* around its path, offset graph; forward Dubins curves
    connect_iterations: 5000   # RRTConnect iterations before no_path
    max_iterations: 5000       # RRT* iterations at most
    tube_m: 1                  # RRT* samples within this distance of the first path [m]
    density_window: 100        # iterations of the moving average of new tree vertices
    density_threshold: 0.05    # RRT* stops when fewer new vertices per iteration than this (new states that cannot improve the path are rejected)
    offset_spacing_m: 0.5      # offset graph: vertex spacing along the path [m] (a one-step offset d bends kappa ~ 2 d / spacing^2)
    offsets_per_side: 3        # offset graph: candidates left and right of each vertex
    offset_initial_m: 0.15     # offset graph: candidate spacing at the first iteration, halved per iteration [m]
    offset_iterations: 5       # offset graph: iterations
    weight_curvature: 1        # offset graph: weight of sum kappa^2 ds [m]
    weight_roughness: 1        # offset graph: weight of sum sigma ds [-]
    speed_profile: none        # none (untimed, like the original: no tracking) | curvature_limited (this tool's addition, tracked)
  putn:                        # PUTN (Jian et al.): PF-RRT* on the voxel surface, GPR of tau, NMPC rolled along the path; their node's and MPC.py's defaults
    voxel_m: 0.1               # voxel grid resolution [m]
    step_size_m: 0.2           # PF-RRT*: longest step [m]
    h_surf_car_m: 0.4          # nodes lifted this far along their normal [m]
    neighbor_radius_m: 1       # PF-RRT*: rewiring radius, 3D [m]
    goal_bias: 0.15            # PF-RRT*: probability of sampling the goal
    goal_threshold_m: 1        # PF-RRT*: a node this close to the goal may connect to it [m]
    iterations_per_call: 700   # PF-RRT*: iterations of one call (theirs: 5000 or 100 ms, whichever first; 100 ms is ~700 here)
    max_calls: 10              # PF-RRT*: calls before no_path (their max_initial_time 1000 ms)
    radius_fit_plane_m: 1      # plane fit: half-width of the (2k+1)^2 x 7 voxel box [m]
    w_fit_plane: 0.4           # tau = min(1, w_fit_plane (w_flatness f + w_slope slope_deg + w_sparsity pi))
    w_flatness: 4000
    w_slope: 0.4               # per degree
    w_sparsity: 0.4
    ratio_min: 0.25            # sparsity: linear between these shares of empty columns
    ratio_max: 0.4
    conv_thre: 0.1152          # sparsity: only when 1 / trace(covariance of the empty cells) exceeds this
    gpr_max_points: 400        # GPR of tau: trained on this many tree nodes nearest the path
    mpc_horizon: 10            # NMPC steps
    mpc_step_s: 0.2            # NMPC step [s]
    mpc_q: [1.2, 1.2, 0]       # NMPC state weights (x, y, yaw)
    mpc_r: [0.2, 0.15]         # NMPC control weights (speed, steering)
    mpc_max_evaluations: 80    # NMPC solver evaluations per step (their IPOPT's 80 iterations)
    mpc_replan_s: 0.01         # NMPC re-planned this often, the first control applied in between (their replan_period) [s]
