terrain: small_hills.pcd
mapping: {bounds: [-1, 1, -1, 1], yaw_cells: 8}
pairs: {file: pairs_not_numeric.csv}
