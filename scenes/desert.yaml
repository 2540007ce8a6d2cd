# The authors' desert terrain (../shared/scenes/desert.pcd, not copied here), with their settings.
name: desert
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
pairs:
  random: {count: 200, seed: 1, min_distance_m: 3.0}
