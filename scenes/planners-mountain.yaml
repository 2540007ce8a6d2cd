# The planner ablation on the authors' mountain terrain (issue 7; the Table II of methods is table2-mountain.yaml): front ends x solver drivers x
# terrain models on the same 50 random pairs, reference profile. uneven bench writes one summary
# row per variant; tracking included.
name: planners-mountain
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/mountain.pcd
config: ../configs/reference.yaml
# Both front ends forward-only, like the authors' robot (hybrid A* has forward primitives).
frontend: {state_space: dubins}
pairs:
  random: {count: 50, seed: 7, min_distance_m: 3.0}
grid:
  frontend.planner: [rrtstar, hybrid_astar]
  backend.driver: [phr, auglag]
  backend.terrain_model: [full, flat]
