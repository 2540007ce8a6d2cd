name: fuzz
terrain: t.pcd
mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}
backend: {driver: auglag, samples_per_piece: 8}
tracking: {mpc_q: [1, 2, 3], noise_position_m: 0.01}
pairs:
  list:
    - {start: [0, 0, 0], goal: [1, 1, 1.5]}
    - {start: [-1, 0, 3], goal: [1, -1, -1]}
grid: {backend.weight_time: [100, 500], frontend.planner: [rrtstar, hybrid_astar]}
