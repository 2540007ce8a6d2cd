# The terrain-model ablation on the authors' desert terrain tracked by both plants (issue 19): the
# same 100 random pairs planned with the full terrain-coupled dynamics and with
# backend.terrain_model: flat, each trajectory driven by the kinematic robot (CONTRACT.md 10) and
# by the bullet plant (physics: suspension, tyres that slide beyond mu F_z, command latency).
# Each flat variant is compared pair by pair with the full plan tracked by the same plant.
# Reference profile, as every comparison with the authors.
name: plants-desert
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
pairs:
  random: {count: 100, seed: 1, min_distance_m: 3.0}
variants:
  - {name: full-kinematic, set: {backend.terrain_model: full, tracking.plant: kinematic}}
  - {name: flat-kinematic, baseline: full-kinematic, set: {backend.terrain_model: flat, tracking.plant: kinematic}}
  - {name: full-bullet, set: {backend.terrain_model: full, tracking.plant: bullet}}
  - {name: flat-bullet, baseline: full-bullet, set: {backend.terrain_model: flat, tracking.plant: bullet}}
