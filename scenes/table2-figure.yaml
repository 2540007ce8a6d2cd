# One pair of scenes/table2-mountain.yaml (its pair 3), every method, for the paper's Fig. 7 in
# kind: results/figures/table2/ is drawn from it by scripts/plot_table2.sh.
name: table2-figure
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
pairs:
  list:
    - {start: [-2.225000, -0.425000, 1.905290], goal: [-0.275000, 3.825000, -1.445513]}
variants:
  - {name: proposed, set: {method: proposed}}
  - {name: putn, set: {method: putn, methods.putn.w_slope: 0.1}}
  - name: wang
    set: {method: wang, methods.wang.rho_velocity: 10000000, methods.wang.piece_length_m: 1.5,
          methods.wang.rho_time: 100}
  - name: krusi-timed
    set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1,
          methods.krusi.speed_profile: curvature_limited}
