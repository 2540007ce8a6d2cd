# The tuning sweep of the method putn (issue 31, results/README.md "The paper's Table II"): on 50
# pairs that are not the reported ones (seed 99; table2-*.yaml use seed 1), reference profile.
# w_slope: their node file's 0.4 and their simulation configs' 0.1 per degree, and a tenth of
# that; mpc_r: their weight on the speed command and a tenth of it (the robot lags the reference).
name: tuning-putn-mountain
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
method: putn
pairs:
  random: {count: 50, seed: 99, min_distance_m: 3.0}
grid:
  methods.putn.w_slope: [0.4, 0.1, 0.01]
  methods.putn.mpc_r: [[0.2, 0.15], [0.02, 0.15]]
