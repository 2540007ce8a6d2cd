# The tuning sweep of the method wang (issue 31, results/README.md "Tuning the competitors"): on
# 50 pairs that are not the reported ones (seed 99; table2-*.yaml use seed 1), reference profile.
name: tuning-wang-mountain
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
method: wang
pairs:
  random: {count: 50, seed: 99, min_distance_m: 3.0}
grid:
  methods.wang.rho_velocity: [1000, 100000, 10000000]
  methods.wang.piece_length_m: [0.5, 1.0, 1.5]
  methods.wang.rho_time: [100, 1000]
