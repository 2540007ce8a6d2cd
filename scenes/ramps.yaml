# Generated terrain: uneven scene generate --kind ramps --seed 1 --size 6.5 --density 400
name: ramps
terrain: ramps.pcd
mapping:
  bounds: [-3, 3, -3, 3]
pairs:
  random: {count: 20, seed: 1, min_distance_m: 2.0}
