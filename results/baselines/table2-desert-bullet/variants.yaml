- name: "proposed"
  set: {method: proposed}
- name: "putn"
  set: {method: putn, methods.putn.w_slope: 0.1}
- name: "wang"
  set: {method: wang, methods.wang.rho_velocity: 10000000, methods.wang.piece_length_m: 1.5, methods.wang.rho_time: 100}
- name: "krusi"
  set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1}
- name: "krusi-timed"
  set: {method: krusi, methods.krusi.tube_m: 2.0, methods.krusi.density_threshold: 0.1, methods.krusi.speed_profile: curvature_limited}
