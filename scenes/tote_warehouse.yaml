# A tote under warehouse lighting: LED or fluorescent ceiling panels (spectral illuminants, materials/
# illuminants.yaml) and a dim constant fill, seen through a typical industrial RGB sensor's spectral response
# (materials/cameras.yaml). Items mix every material family, films and clear polymers included.
name: tote_warehouse
render:
  spp: 64
  max_depth: 16
  exposure: 1.0
  camera_response: industrial_rgb
camera:
  resolution: [256, 256]
  fov_deg: 50
  height: {uniform: [0.75, 0.9]}
  xy_jitter: {uniform: [[-0.03, -0.03], [0.03, 0.03]]}
tote:
  inner_size: {uniform: [[0.34, 0.26, 0.12], [0.42, 0.32, 0.16]]}
  wall_thickness: {uniform: [0.006, 0.012]}
  color: {uniform: [[0.05, 0.05, 0.05], [0.4, 0.4, 0.5]]}
  yaw_deg: {uniform: [-10, 10]}
floor:
  color: {uniform: [[0.2, 0.2, 0.2], [0.45, 0.45, 0.45]]}
objects:
  count: {randint: [3, 6]}
  pool: ["*"]
  size: {uniform: [0.06, 0.11]}
  materials: {diffuse: 2, specular: 1, transparent: 1, soft_plastic: 1, hard_plastic: 1}
lighting:
  environment: {type: constant, radiance: {uniform: [0.05, 0.2]}}
  sphere: null
  panels:
    count: {randint: [1, 3]}
    size: {uniform: [[0.8, 0.15], [1.4, 0.4]]}
    height: {uniform: [2.2, 3.0]}
    spread_xy: [0.8, 0.8]
    yaw_deg: {uniform: [0, 180]}
    radiance: {uniform: [40, 100]}
    spectrum: {choice: [led_cool_white, led_neutral_white, led_warm_white, fluorescent_triband, fluorescent_cool_white]}
physics:
  max_steps: 4800
max_attempts: 8          # tote layouts: about 4 in 10 lose an item over the rim (see tote.yaml)
