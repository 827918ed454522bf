# ToteMVS (thesis "Making It Clear"): 8 items dropped from a fixed height onto a plane, into a randomly
# rotated tote in half of the scenes; six cameras on a ring look into it. Plane colour uniform in [0, 0.5]
# per channel; an HDRI (library:*, one per scene from your HDRI library or else the three bundled ones; random
# rotation and intensity) plus a black-body sphere light of random position, intensity, colour temperature and
# radius; each item's material class uniform over diffuse / specular / transparent with random texture, bump
# and roughness (materials/*.yaml).
# Export for MVSFormer / IterMVS: datagen export mvsnet OUT/ MVS/ (see README).
name: tote_mvs
render:
  spp: 64
  max_depth: 16
  exposure: 1.0
camera:
  resolution: [768, 768]
  fov_deg: 50
  target_jitter: {uniform: [[-0.02, -0.02, 0.0], [0.02, 0.02, 0.02]]}
  rig:
    count: 6
    radius: {uniform: [0.4, 0.48]}
    height: {uniform: [0.55, 0.7]}
    start_deg: {uniform: [0, 60]}
    jitter: {uniform: [[-0.01, -0.01, -0.01], [0.01, 0.01, 0.01]]}
tote:
  probability: 0.5
  inner_size: {uniform: [[0.36, 0.27, 0.12], [0.42, 0.32, 0.16]]}
  wall_thickness: {uniform: [0.02, 0.03]}   # see README: thinner walls seen from opposite views trip gtcheck
  color: {uniform: [[0.05, 0.05, 0.05], [0.6, 0.6, 0.6]]}
  yaw_deg: {uniform: [-180, 180]}
floor:
  color: {uniform: [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]}
objects:
  count: 8
  pool: ["*"]
  size: {uniform: [0.06, 0.1]}
  drop_height: 0.3
  materials: {diffuse: 1, specular: 1, transparent: 1}
lighting:
  environment:
    type: hdri
    path: library:*
    radiance: {uniform: [0.5, 1.5]}
    rotation_deg: {uniform: [0, 360]}
  sphere:
    radius: {uniform: [0.03, 0.1]}
    height: {uniform: [0.9, 1.5]}
    offset_xy: {uniform: [[-0.6, -0.6], [0.6, 0.6]]}
    radiance: {uniform: [10, 50]}
    spectrum: blackbody
    temperature_k: {uniform: [2700, 6500]}
physics:
  max_steps: 6000
  require_inside: false        # items may land on the rim or beside the tote, as in ToteMVS ...
  scatter_limit: 0.5           # ... but must stay near the cameras' view
  rolling_friction: 0.01       # a carpet-like plane: cans and balls do not roll out of view
max_attempts: 8
