- name: "full"
  set: {backend.terrain_model: full}
- name: "flat"
  set: {backend.terrain_model: flat}
- name: "reverse"
  set: {backend.terrain_model: full, frontend.state_space: reeds_shepp}
