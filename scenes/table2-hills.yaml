# The paper's Table II on the default generated hills (`uneven scene generate --kind hills`, 10 m,
# the terrain of scenes/default.yaml and scenes/ci.yaml): the four methods on the same 200 random
# pairs, with the parameters and the authors' settings of scenes/table2-mountain.yaml (issue 31: the
# table on two generated scenes beside the authors' two). Nothing is tuned here.
name: table2-hills
terrain: hills.pcd
config: ../configs/reference.yaml
mapping: {bounds: [-5, 5, -5, 5]}
pairs:
  random: {count: 200, seed: 1, min_distance_m: 3.0}
variants:
  - {name: proposed, set: {method: proposed}}
  # Their node's and MPC.py's defaults but w_slope 0.1 per degree (their simulation configs'),
  # the best of 6 on scenes/tuning-putn-mountain.yaml (seed 99): 21 / 50 ok against 11 / 50.
  - {name: putn, set: {method: putn, methods.putn.w_slope: 0.1}}
  # Tuned on scenes/tuning-wang-mountain.yaml (seed 99): their rho_velocity 1 000 was set for
  # v_max = 4 m/s; for this robot's 0.5 m/s the cubic penalty of |v|^2 - v_max^2 is 512 x weaker
  # per cm/s over the limit. Lowest tracking error and worst violation of 18 variants.
  - name: wang
    set: {method: wang, methods.wang.rho_velocity: 10000000, methods.wang.piece_length_m: 1.5,
          methods.wang.rho_time: 100}
  # Untimed, like the original: t_p and kappa_m only, no tracking. Tuned on
  # scenes/tuning-krusi-mountain.yaml (seed 99): every tube and stopping threshold of the 9 gave
  # the same ok count and kappa_m within 1.5 %; the widest tube with the earliest stop is the
  # fastest (89 ms against 203 ms at the defaults).
  - {name: krusi, set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1}}
  # This tool's addition: the same paths timed by a curvature-limited speed profile, tracked.
  - name: krusi-timed
    set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1,
          methods.krusi.speed_profile: curvature_limited}
