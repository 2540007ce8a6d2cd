# The authors' mountain terrain (../shared/scenes/mountain.pcd, not copied here), with their settings.
name: mountain
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
pairs:
  random: {count: 200, seed: 1, min_distance_m: 3.0}
