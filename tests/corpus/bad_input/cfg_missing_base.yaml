terrain: small_hills.pcd
config: ../no_such_base.yaml
pairs: {list: [{start: [0, 0, 0], goal: [0.5, 0.5, 0]}]}
