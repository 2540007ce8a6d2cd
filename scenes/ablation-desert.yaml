# The terrain-model ablation on the authors' desert terrain (issue 6): the same 100 random pairs
# planned with the full terrain-coupled dynamics and with backend.terrain_model: flat, every
# trajectory tracked by the simulated robot. Reference profile, as every comparison with the authors.
name: ablation-desert
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
pairs:
  random: {count: 100, seed: 1, min_distance_m: 3.0}
variants:
  - {name: full, set: {backend.terrain_model: full}}
  - {name: flat, set: {backend.terrain_model: flat}}
