# The 200 x 200 m field of scenes/field200.yaml as a GeoTIFF elevation model at 5 cm (UTM 32N),
# written by scripts/make_field_scene.sh (38 MB, not committed): the same generated hills (seed
# 1), sampled on a pixel lattice instead of jittered points, 400 pixels/m^2 against the cloud's
# 100 points/m^2. Only the terrain and the pairs are given, as a field user would.
name: field200-dem
terrain: generated/field200-5cm.tif
pairs:
  random: {count: 50, seed: 1, min_distance_m: 30}
