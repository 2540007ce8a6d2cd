- name: "full"
  set: {backend.terrain_model: full}
- name: "flat"
  set: {backend.terrain_model: flat}
- name: "forward"
  set: {backend.terrain_model: full, frontend.state_space: dubins}
