terrain: small_hills.pcd
mapping: {xy_resolutoin: 0.1}
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
