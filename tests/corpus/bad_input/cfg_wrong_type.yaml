terrain: small_hills.pcd
mapping: {iterations: two}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
