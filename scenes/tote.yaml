# A tote on a floor with a handful of items dropped into it, one camera looking down. Like ToteMVS, each item's
# material class is drawn uniformly from diffuse / specular / transparent, with random texture, bump and
# roughness (materials/*.yaml); a procedural studio environment and a black-body sphere light of random colour
# temperature light it.
name: tote
render:
  spp: 64
  max_depth: 16            # glass needs long paths
  exposure: 1.0
camera:
  resolution: [256, 256]
  fov_deg: 50
  height: {uniform: [0.75, 0.9]}          # m above the floor
  xy_jitter: {uniform: [[-0.03, -0.03], [0.03, 0.03]]}
  target_jitter: {uniform: [[-0.02, -0.02, 0.0], [0.02, 0.02, 0.0]]}
tote:
  inner_size: {uniform: [[0.34, 0.26, 0.12], [0.42, 0.32, 0.16]]}   # x, y, depth (m)
  wall_thickness: {uniform: [0.006, 0.012]}
  color: {uniform: [[0.05, 0.1, 0.2], [0.3, 0.5, 0.8]]}
  yaw_deg: {uniform: [-10, 10]}
floor:
  color: {uniform: [[0.2, 0.2, 0.2], [0.5, 0.5, 0.5]]}
objects:
  count: {randint: [3, 6]}
  pool: ["*"]
  size: {uniform: [0.06, 0.11]}            # largest extent after scaling (m)
  materials: {diffuse: 1, specular: 1, transparent: 1}
lighting:
  environment: {type: studio, radiance: {uniform: [0.4, 0.9]}, rotation_deg: {uniform: [0, 360]}}
  sphere:
    radius: {uniform: [0.04, 0.08]}
    height: {uniform: [1.0, 1.4]}
    offset_xy: {uniform: [[-0.5, -0.5], [0.5, 0.5]]}
    radiance: {uniform: [20, 60]}                  # luminance of the bulb's surface
    spectrum: blackbody
    temperature_k: {uniform: [2700, 6500]}
physics:
  max_steps: 4800
max_attempts: 8          # about 4 in 10 layouts lose an item over the rim; 8 tries leave 1 scene in ~1500 unmade
