- name: "default"
  set: {}
