terrain: small_hills.pcd
mapping: {yaw_cells: 0}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
