# A rugged field (issue 32): the authors' desert cloud tiled 8 x 8 with mirrored copies that meet at
# their edges, turned by 0.6 rad and moved to UTM-like coordinates (x ~ 6e5, y ~ 5e6), written by
# scripts/make_field_scene.sh (not committed). Its passages between ridges are the authors' own,
# sixty-four times over. The scenario names only the terrain and the pairs: the rest is defaults.
name: field-desert
terrain: generated/desert-8x8.pcd
pairs:
  random: {count: 50, seed: 1, min_distance_m: 30}
