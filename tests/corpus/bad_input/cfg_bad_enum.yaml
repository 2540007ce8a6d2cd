terrain: small_hills.pcd
backend: {driver: lbfgs}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
