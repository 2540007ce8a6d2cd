# The tuning sweep of the method krusi (issue 31, results/README.md "The paper's Table II"): on
# 50 pairs that are not the reported ones (seed 99; table2-*.yaml use seed 1), reference profile,
# untimed (t_p and the path's curvature).
name: tuning-krusi-mountain
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
method: krusi
pairs:
  random: {count: 50, seed: 99, min_distance_m: 3.0}
grid:
  methods.krusi.tube_m: [0.5, 1.0, 2.0]
  methods.krusi.density_threshold: [0.02, 0.05, 0.1]
