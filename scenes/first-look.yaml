# The README's first figure (scripts/plot_first_look.sh): the default generated hills
# (scenes/hills.pcd, the terrain of scenes/default.yaml), eight random pairs at least 5 m apart,
# the planner as shipped (Reeds-Shepp: it may reverse).
name: first-look
terrain: hills.pcd
mapping: {bounds: [-5, 5, -5, 5]}
pairs:
  random: {count: 8, seed: 7, min_distance_m: 5.0}
