# A tote lit by a real HDRI, one drawn per scene from a folder and randomly rotated and scaled, plus a
# black-body sphere light. `library:*` draws from your HDRI library (--hdri-library DIR or $DATAGEN_HDRI_LIBRARY),
# else from the three bundled with datagen (assets/hdri); `path` may also be any .hdr/.exr file or folder.
name: tote_hdri
render:
  spp: 64
  max_depth: 16
  exposure: 1.0
camera:
  resolution: [256, 256]
  fov_deg: 50
  height: {uniform: [0.75, 0.9]}
  xy_jitter: {uniform: [[-0.03, -0.03], [0.03, 0.03]]}
tote:
  inner_size: {uniform: [[0.34, 0.26, 0.12], [0.42, 0.32, 0.16]]}
  wall_thickness: {uniform: [0.006, 0.012]}
  color: {uniform: [[0.05, 0.1, 0.2], [0.3, 0.5, 0.8]]}
  yaw_deg: {uniform: [-10, 10]}
floor:
  color: {uniform: [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]}
objects:
  count: {randint: [3, 6]}
  pool: ["*"]
  size: {uniform: [0.06, 0.11]}
  materials: {diffuse: 1, specular: 1, transparent: 1}
lighting:
  environment:
    type: hdri
    path: library:*
    radiance: {uniform: [0.5, 1.5]}
    rotation_deg: {uniform: [0, 360]}
  sphere:
    radius: {uniform: [0.04, 0.08]}
    height: {uniform: [1.0, 1.4]}
    offset_xy: {uniform: [[-0.5, -0.5], [0.5, 0.5]]}
    radiance: {uniform: [10, 40]}
    spectrum: blackbody
    temperature_k: {uniform: [2700, 6500]}
physics:
  max_steps: 4800
max_attempts: 8          # tote layouts: about 4 in 10 lose an item over the rim (see tote.yaml)
