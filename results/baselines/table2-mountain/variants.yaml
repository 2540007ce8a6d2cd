- name: "frontend.planner=rrtstar backend.driver=phr backend.terrain_model=full"
  set: {frontend.planner: rrtstar, backend.driver: phr, backend.terrain_model: full}
- name: "frontend.planner=rrtstar backend.driver=phr backend.terrain_model=flat"
  set: {frontend.planner: rrtstar, backend.driver: phr, backend.terrain_model: flat}
- name: "frontend.planner=rrtstar backend.driver=auglag backend.terrain_model=full"
  set: {frontend.planner: rrtstar, backend.driver: auglag, backend.terrain_model: full}
- name: "frontend.planner=rrtstar backend.driver=auglag backend.terrain_model=flat"
  set: {frontend.planner: rrtstar, backend.driver: auglag, backend.terrain_model: flat}
- name: "frontend.planner=hybrid_astar backend.driver=phr backend.terrain_model=full"
  set: {frontend.planner: hybrid_astar, backend.driver: phr, backend.terrain_model: full}
- name: "frontend.planner=hybrid_astar backend.driver=phr backend.terrain_model=flat"
  set: {frontend.planner: hybrid_astar, backend.driver: phr, backend.terrain_model: flat}
- name: "frontend.planner=hybrid_astar backend.driver=auglag backend.terrain_model=full"
  set: {frontend.planner: hybrid_astar, backend.driver: auglag, backend.terrain_model: full}
- name: "frontend.planner=hybrid_astar backend.driver=auglag backend.terrain_model=flat"
  set: {frontend.planner: hybrid_astar, backend.driver: auglag, backend.terrain_model: flat}
