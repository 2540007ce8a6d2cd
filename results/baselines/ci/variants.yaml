- name: "full"
  set: {backend.terrain_model: full}
- name: "flat"
  set: {backend.terrain_model: flat}
