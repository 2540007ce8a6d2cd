- name: "planner=rrtstar driver=phr terrain_model=full"
  set: {frontend.planner: rrtstar, backend.driver: phr, backend.terrain_model: full}
- name: "planner=rrtstar driver=phr terrain_model=flat"
  set: {frontend.planner: rrtstar, backend.driver: phr, backend.terrain_model: flat}
- name: "planner=rrtstar driver=auglag terrain_model=full"
  set: {frontend.planner: rrtstar, backend.driver: auglag, backend.terrain_model: full}
- name: "planner=rrtstar driver=auglag terrain_model=flat"
  set: {frontend.planner: rrtstar, backend.driver: auglag, backend.terrain_model: flat}
- name: "planner=hybrid_astar driver=phr terrain_model=full"
  set: {frontend.planner: hybrid_astar, backend.driver: phr, backend.terrain_model: full}
- name: "planner=hybrid_astar driver=phr terrain_model=flat"
  set: {frontend.planner: hybrid_astar, backend.driver: phr, backend.terrain_model: flat}
- name: "planner=hybrid_astar driver=auglag terrain_model=full"
  set: {frontend.planner: hybrid_astar, backend.driver: auglag, backend.terrain_model: full}
- name: "planner=hybrid_astar driver=auglag terrain_model=flat"
  set: {frontend.planner: hybrid_astar, backend.driver: auglag, backend.terrain_model: flat}
