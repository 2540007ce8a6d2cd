# Scale benchmark (issue 7): 1 000 random pairs on the authors' desert terrain, tracking included.
name: desert-1000
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
pairs:
  random: {count: 1000, seed: 11, min_distance_m: 3.0}
