# The shelf recipe on the real Amazon Kiva pod (kiva_shelf from the pybullet wheel's own data): its boards
# and dividers collide as the SDF's 21 boxes, its mesh renders, and its 14 front compartments (found from the
# boards, datagen/sdf_model.py) are filled, labelled and banded like the procedural bins.
name: shelf_kiva
layout: shelf
render:
  spp: 36
  max_depth: 16
  rr_depth: 3              # 1.55x the efficiency of 8 on this recipe's scene (docs/rendering.md)
  barrier_spp_factor: 4    # 4 x spp where bands are seen: most of the error is there (docs/rendering.md)
camera:
  resolution: [612, 512]
  fov_deg: 50
  stereo: {baseline: {uniform: [0.06, 0.1]}}
shelf:
  model: pybullet_data:kiva_shelf/model.sdf
  bins:
    kinds: {fabric: 1, hard: 1}       # the pod's mesh in a palette colour, woven or laminate; a label per board
  bands:
    materials: {elastic_translucent: 3, elastic_opaque: 2}
  fill: {uniform: [0.2, 1.0]}
  view:
    distance: {uniform: [0.8, 1.1]}
objects:
  pool: ["*"]
  size: {uniform: [0.07, 0.15]}
  materials: {diffuse: 2, specular: 1, transparent: 1}
lighting:
  environment: {type: studio, radiance: {uniform: [0.6, 1.2]}, rotation_deg: {uniform: [0, 360]}}
  sphere:
    radius: {uniform: [0.1, 0.2]}
    height: {uniform: [2.0, 2.6]}
    offset_xy: {uniform: [[-0.8, -1.8], [0.8, -1.0]]}
    radiance: {uniform: [40, 90]}
    spectrum: blackbody
    temperature_k: {uniform: [3000, 6500]}
