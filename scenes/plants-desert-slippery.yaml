# A scene where terrain-awareness should matter (issue 19): the authors' desert driven faster on
# slippery ground. The robot's limits follow from its tyres instead of the authors' values:
# friction mu 0.6 caps what the ground can give at 0.6 g = 5.9 m/s^2 in any direction, gravity
# included, so that is a_lon and a_lat, and a parked robot slides where tan(inclination) > 0.6,
# so c_min = cos(atan 0.6) = 0.857; v_max 0.8 m/s, the authors' MPC speed bound. A plan that
# ignores the terrain (flat) is planned with the same limits but without gravity along the slope
# and the body-frame speed, so it asks the tyres for more than they hold; the bullet plant shows
# whether that matters when driven. Nothing here is tuned to a result. Reference profile.
name: plants-desert-slippery
terrain: ${UNEVEN_SHARED_DIR:-../../shared}/scenes/desert.pcd
config: ../configs/reference.yaml
limits: {v_max_mps: 0.8, a_lon_mps2: 5.886, a_lat_mps2: 5.886, c_min: 0.857}
tracking: {friction_mu: 0.6}
pairs:
  random: {count: 100, seed: 1, min_distance_m: 3.0}
variants:
  - {name: full-kinematic, set: {backend.terrain_model: full, tracking.plant: kinematic}}
  - {name: flat-kinematic, baseline: full-kinematic, set: {backend.terrain_model: flat, tracking.plant: kinematic}}
  - {name: full-bullet, set: {backend.terrain_model: full, tracking.plant: bullet}}
  - {name: flat-bullet, baseline: full-bullet, set: {backend.terrain_model: flat, tracking.plant: bullet}}
