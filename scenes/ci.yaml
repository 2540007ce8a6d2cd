# The CI regression benchmark (.ci/run): the default terrain, 20 random pairs, the terrain-aware
# planner as shipped (Reeds-Shepp front end: it may reverse), its flat ablation, and the
# forward-only car (Dubins front end). Gated by `uneven check` on results/thresholds/ci.yaml
# (non-timing metrics only); the committed baseline is results/baselines/ci/.
name: ci
terrain: hills.pcd
# The 10 m area the committed baseline was measured on (the default, auto, would map all 10.5 m
# of the cloud and draw other pairs).
mapping: {bounds: [-5, 5, -5, 5]}
pairs:
  random: {count: 20, seed: 2, min_distance_m: 3.0}
variants:
  - {name: full, set: {backend.terrain_model: full}}
  - {name: flat, set: {backend.terrain_model: flat}}
  - {name: forward, set: {backend.terrain_model: full, frontend.state_space: dubins}}
