# The planner ablation on the authors' desert terrain (issue 7; the Table II of methods is table2-desert.yaml): front ends x solver drivers x
# terrain models on the same 50 random pairs, reference profile. uneven bench writes one summary
# row per variant; tracking included.
name: planners-desert
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
# Both front ends forward-only, like the authors' robot (hybrid A* has forward primitives).
frontend: {state_space: dubins}
pairs:
  random: {count: 50, seed: 7, min_distance_m: 3.0}
grid:
  frontend.planner: [rrtstar, hybrid_astar]
  backend.driver: [phr, auglag]
  backend.terrain_model: [full, flat]
