# Real scanned objects from your asset library in a tote: import them first, e.g.
#   datagen assets import --manifest my_scans.tsv    (or: datagen assets import scan.obj --category mug)
# Each object keeps its own texture and its default material class ("asset" family).
name: tote_scans
render:
  spp: 64
  max_depth: 16
  exposure: 1.0
camera:
  resolution: [384, 384]
  fov_deg: 50
  height: {uniform: [0.75, 0.85]}
  xy_jitter: {uniform: [[-0.03, -0.03], [0.03, 0.03]]}
tote:
  inner_size: {uniform: [[0.40, 0.30, 0.14], [0.44, 0.34, 0.16]]}
  wall_thickness: {uniform: [0.006, 0.01]}
  color: {uniform: [[0.1, 0.15, 0.3], [0.3, 0.4, 0.7]]}
  yaw_deg: {uniform: [-10, 10]}
floor:
  color: {uniform: [[0.25, 0.25, 0.25], [0.45, 0.45, 0.45]]}
objects:
  count: {randint: [5, 8]}
  pool: ["origin:library"]
  scale: {uniform: [0.95, 1.05]}           # true size, +-5 %
  materials: {asset: 1.0}
lighting:
  environment: {type: constant, radiance: {uniform: [0.5, 0.8]}}
  sphere:
    radius: {uniform: [0.04, 0.08]}
    height: {uniform: [1.0, 1.4]}
    offset_xy: {uniform: [[-0.4, -0.4], [0.4, 0.4]]}
    radiance: {uniform: [25, 50]}
physics:
  max_steps: 4800
max_attempts: 4
