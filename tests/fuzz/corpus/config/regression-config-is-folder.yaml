# The .uthors' tings.
name: mountain
terrain: ${UNEVEL_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: !../configs/refer;nce.yaml
pairs:
  random: {count: 215, seed: 1, min_distance_m: 3.0}
