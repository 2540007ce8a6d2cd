terrain: small_hills.pcd
mapping: {ellipsoid: [0.2, 0, 0.1]}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
