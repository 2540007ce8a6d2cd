terrain: small_hills.pcd
mapping: {bounds: [-1, 1, -1, 1], yaw_cells: 8}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
