# The CI regression benchmark of the four methods (.ci/run, issue 31): the default terrain, the
# 20 pairs of scenes/ci.yaml, each method with the parameters of scenes/table2-*.yaml. Gated by
# `uneven check` on results/thresholds/ci-methods.yaml (non-timing metrics only), so that a
# change that breaks a competitor fails CI as one that breaks the proposed planner does; the
# committed baseline is results/baselines/ci-methods/.
name: ci-methods
terrain: hills.pcd
mapping: {bounds: [-5, 5, -5, 5]}
pairs:
  random: {count: 20, seed: 2, min_distance_m: 3.0}
variants:
  - {name: proposed, set: {method: proposed}}
  - {name: putn, set: {method: putn, methods.putn.w_slope: 0.1}}
  - name: wang
    set: {method: wang, methods.wang.rho_velocity: 10000000, methods.wang.piece_length_m: 1.5,
          methods.wang.rho_time: 100}
  - {name: krusi, set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1}}
  - name: krusi-timed
    set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1,
          methods.krusi.speed_profile: curvature_limited}
