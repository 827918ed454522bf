# Items in soft plastic film and hard plastic clamshells on a table or conveyor (the simulated tabletop data of
# "Depth Estimation Through Translucent Surfaces": about 2/3 of items in soft plastic, 1/3 in hard plastic). A
# robot may grasp through film but not through a clamshell, so `depth` ignores soft film and keeps hard plastic.
# Each scene renders with and without its packaging; a rectified stereo pair looks down from a random direction.
name: tabletop
layout: tabletop
render:
  spp: 64
  max_depth: 16
  exposure: auto           # metered per scene (docs/rendering.md#auto-exposure)
  tone: shoulder           # highlights rolled off, not clipped (docs/rendering.md#tone-curve)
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
  look: concrete                      # a warehouse floor, not one flat colour (docs/materials-and-lighting.md)
objects:
  pool: ["*"]
  size: {uniform: [0.07, 0.13]}
  materials: {diffuse: 2, specular: 1, transparent: 1}
lighting:
  # a distribution centre: rows of linear LED high-bays along the aisle, and the rest of the hall, dim, from the
  # bundled empty-warehouse HDRI (docs/materials-and-lighting.md#warehouse-ceiling says why these figures)
  environment: {type: hdri, path: "bundled:empty_warehouse_01_1k.hdr", radiance: {uniform: [1.5, 3.0]},
                rotation_deg: {uniform: [0, 360]}, peak: 1.5}   # its own lamps and windows dimmed
  sphere: null
  ceiling:
    rows: 3                              # a packing station under the hall's rows
    per_row: 5
    row_spacing: {uniform: [2.8, 3.4]}   # m: as over the shelf aisles
    spacing: {uniform: [2.4, 3.6]}       # m between fixtures along a row, about their mounting height / 2
    height: {uniform: [5.0, 7.0]}        # m above the floor
    size: {uniform: [[1.0, 0.25], [1.4, 0.4]]}    # the fixture's lens, m
    tilt_deg: {uniform: [25, 40]}        # aisle optics: light thrown sideways onto the rack faces
    center_xy: {uniform: [[-1.5, -1.5], [1.5, 1.5]]}    # the table anywhere under the grid
    radiance: {uniform: [150, 300]}
    spectrum: {choice: [led_neutral_white, led_cool_white, led_neutral_white, led_warm_white, fluorescent_triband]}
physics:
  max_steps: 4800
  require_inside: false
  friction: 0.8
  rolling_friction: 0.003     # film and blister packs slide but hardly roll
  scatter_limit: 0.3         # m from the centre: on the table top or the belt
max_attempts: 4
