# Items in soft plastic film and hard plastic clamshells on a table or conveyor (the simulated tabletop data of
# "Depth Estimation Through Translucent Surfaces": about 2/3 of items in soft plastic, 1/3 in hard plastic). A
# robot may grasp through film but not through a clamshell, so `depth` ignores soft film and keeps hard plastic.
# Each scene renders with and without its packaging; a rectified stereo pair looks down from a random direction.
name: tabletop
layout: tabletop
render:
  spp: 64
  max_depth: 16
camera:
  resolution: [640, 512]
  fov_deg: 55
  stereo: {baseline: {uniform: [0.03, 0.05]}}   # 35-80 px of disparity at 640 px: inside every matcher's range
tabletop:
  count: {choice: [1, 2, 3]}
  packaging:
    types: {soft: 2, hard: 1, none: 0}
floor:
  color: {uniform: [[0.2, 0.2, 0.2], [0.45, 0.45, 0.45]]}
objects:
  pool: ["*"]
  size: {uniform: [0.07, 0.13]}
  materials: {diffuse: 2, specular: 1, transparent: 1}
lighting:
  environment: {type: studio, radiance: {uniform: [0.6, 1.2]}, rotation_deg: {uniform: [0, 360]}}
  sphere:
    radius: {uniform: [0.08, 0.15]}
    height: {uniform: [1.8, 2.4]}
    offset_xy: {uniform: [[-0.8, -0.8], [0.8, 0.8]]}
    radiance: {uniform: [40, 90]}
    spectrum: blackbody
    temperature_k: {uniform: [3000, 6500]}
physics:
  max_steps: 4800
  require_inside: false
  friction: 0.8
  rolling_friction: 0.003     # film and blister packs slide but hardly roll
  scatter_limit: 0.3         # m from the centre: on the table top or the belt
max_attempts: 4
