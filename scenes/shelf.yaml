# Shelf compartments behind translucent elastic bands, seen by a rectified stereo pair (the simulated shelf data of
# "Depth Estimation Through Translucent Surfaces"). Each scene renders with and without its bands; `depth`
# ignores the bands, `depth_first` sees them. This recipe holds the paper's 2448x2048 at 64 spp; make shelf-dataset
# renders it at 612x512, 25 spp, denoised (--resolution / --spp).
name: shelf
layout: shelf
render:
  spp: 64                  # multijitter takes square counts
  max_depth: 16
  rr_depth: 3              # Russian roulette from depth 3: 1.3-1.6x the efficiency of 8 here
  barrier_spp_factor: 4    # 4 x spp where bands are seen: most of the error is there (docs/rendering.md)
  exposure: auto           # metered per scene (docs/rendering.md#auto-exposure)
  tone: shoulder           # highlights rolled off, not clipped (docs/rendering.md#tone-curve)
camera:
  resolution: [2448, 2048]      # the paper's industrial stereo camera (5 MP)
  fov_deg: 50
  stereo: {baseline: {uniform: [0.06, 0.1]}}
shelf:
  model: procedural
  bins:
    bays: {choice: [2, 3]}
    rows: {choice: [2, 3]}
    width: {uniform: [0.22, 0.34]}
    height: {uniform: [0.17, 0.25]}
    depth: {uniform: [0.24, 0.34]}
    kinds: {fabric: 3, hard: 1}       # pods are mostly fabric bins; colours from materials/pod_palette.py
    frame_kinds: {metal: 1, painted: 2}
  fill: {uniform: [0.5, 1.2]}         # summed item footprints / compartment floor, as in a stocked pod
  empty_probability: 0.05
  max_items: 16
  repeat: {uniform: [0.0, 0.7]}       # chance an item is the same product as the one before it in its bin
  front_probability: 0.5              # share of bins whose front row reaches the bands (the bands touch it)
  upright_probability: 0.6            # standing as sold (bottles, books, cartons on end), else lying on a face
  bands:
    count: {choice: [0, 1, 2, 2, 3]}
    stretch: {uniform: [1.2, 2.2]}     # stretched / relaxed length; width and thickness shrink by 1/sqrt
    materials: {elastic_translucent: 3, elastic_opaque: 2}
  view:
    distance: {uniform: [0.75, 1.0]}
floor:
  color: {uniform: [[0.2, 0.2, 0.2], [0.45, 0.45, 0.45]]}
  look: concrete                      # a warehouse floor, not one flat colour (docs/materials-and-lighting.md)
objects:
  pool: ["*"]                            # the products (generated product lines and library scans)
  size: {uniform: [0.07, 0.14]}          # largest extent of primitives, if a pool names them (m)
  materials: {asset: 6, specular: 1, transparent: 1}   # mostly their own print; some glossy or see-through
lighting:
  # a distribution centre: rows of linear LED high-bays along the aisle, and the rest of the hall, dim, from the
  # bundled empty-warehouse HDRI (docs/materials-and-lighting.md#warehouse-ceiling says why these figures)
  environment: {type: hdri, path: "bundled:empty_warehouse_01_1k.hdr", radiance: {uniform: [1.5, 3.0]},
                rotation_deg: {uniform: [0, 360]}, peak: 1.5}   # its own lamps and windows dimmed
  sphere: null
  ceiling:
    rows: 3                              # over the camera's aisle (the middle row) and the aisles either side
    per_row: 5
    row_spacing: {uniform: [2.8, 3.4]}   # m: the pitch of a 1 m pod row plus a 2 m aisle
    spacing: {uniform: [2.4, 3.6]}       # m between fixtures along a row, about their mounting height / 2
    height: {uniform: [5.0, 7.0]}        # m above the floor
    size: {uniform: [[1.0, 0.25], [1.4, 0.4]]}    # the fixture's lens, m
    tilt_deg: {uniform: [25, 40]}        # aisle optics: light thrown sideways onto the rack faces
    center_xy: {uniform: [[-1.5, -1.8], [1.5, -1.0]]}   # the middle row above the aisle in front of the shelf
    radiance: {uniform: [150, 300]}
    spectrum: {choice: [led_neutral_white, led_cool_white, led_neutral_white, led_warm_white, fluorescent_triband]}
physics:
  max_steps: 4800
max_attempts: 4
