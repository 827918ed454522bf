# The smallest useful scene: two procedural items in a tote, for quick checks of an install.
name: smoke
render: {spp: 8, max_depth: 12}
camera:
  resolution: [96, 96]
  fov_deg: 50
  height: 0.8
tote:
  inner_size: [0.36, 0.28, 0.12]
  wall_thickness: 0.01
objects:
  count: 2
  pool: [box, sphere, cylinder]
  size: 0.08
  materials: {diffuse: 0.5, transparent: 0.5}
