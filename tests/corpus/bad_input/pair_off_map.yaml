terrain: small_hills.pcd
mapping: {bounds: [-1, 1, -1, 1], yaw_cells: 8}
pairs: {list: [{start: [0.2, 0.2, 0], goal: [3, 0, 0]}]}
