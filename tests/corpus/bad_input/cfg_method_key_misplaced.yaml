name: misplaced
terrain: small_hills.pcd
methods:
  putn:
    rho_time: 1000
pairs:
  list: [{start: [-1.5, -1.0, 0.2], goal: [1.5, 0.5, 0.3]}]
