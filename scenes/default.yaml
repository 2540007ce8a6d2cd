# The bundled default scenario: what `uneven bench` runs with no arguments.
# A generated terrain (uneven scene generate --kind hills --seed 1 --size 10.5 --density 400),
# planned with the default configuration (configs/default.yaml).
name: default
terrain: hills.pcd
pairs:
  random: {count: 20, seed: 1, min_distance_m: 3.0}
