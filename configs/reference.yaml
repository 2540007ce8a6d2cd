# The paper authors' settings and behaviour (ZJU FAST Lab release; ../shared/DESIGN.md section 8).
# Use it for every comparison with their numbers. Only keys that differ from default.yaml matter,
# but all mapping keys are spelled out so the profile reads on its own.

vehicle:
  wheelbase_m: 0.26
  max_steer_rad: 0.5

limits:
  v_max_mps: 0.5
  a_lon_mps2: 5
  a_lat_mps2: 10
  c_min: 0.8
  sigma_max: 0.05

mapping:
  bounds: [-5, 5, -5, 5]       # the authors' fixed 10 m square (their numbers stay comparable)
  origin: [0, 0, 0]            # their frame as it is
  xy_resolution: 0.05
  yaw_layout: reference        # 64 cells of 0.1 rad starting at -(pi + 0.025): not a true ring
  ellipsoid: [0.2, 0.1, 0.1]
  iterations: 2
  forward_offset_m: 0.12       # in their code, not in the paper
  sigma_scale: 3               # their thresholds are on the x3 scale
  min_points: 1                # they fit any non-empty ellipsoid (1 point: sigma 1, occupied)
  unknown_policy: free         # empty ellipsoids count as flat free ground
  crop_box: [-10, 10, -10, 10, -0.01, 5]  # hard-coded in their code
  voxel_leaf_m: 0.01

frontend:
  # Our front end, not theirs (their hybrid A* is frontend.planner: hybrid_astar): Reeds-Shepp
  # curves by default, as in configs/default.yaml; their forward-only robot is
  # frontend.state_space: dubins (scenes/planners-*.yaml compare the two front ends that way).
  state_space: reeds_shepp

backend:
  roughness_cost: sigma_squared  # their code integrates sigma^2 (the paper writes sigma)
  weight_roughness: 10
  weight_time: 500
  piece_length_m: 0.3
  yaw_pieces_per_piece: 2
  mean_speed_mps: 0.5
  time_factor: 1.2
