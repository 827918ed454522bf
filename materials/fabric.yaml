# Woven fabric for any recipe that names it (the shelf's own bins take the pod palette's woven look instead,
# datagen/materials/pod_looks.py): Lambertian, always a fine procedural weave of noise, stripes or
# checks at 8-24 tiles per metre, with a bump. Its texture is what stereo matchers lock onto on real pods.
name: fabric
material_class: diffuse
description: woven fabric of fabric bins; fine procedural texture and bump
variants:
  woven:
    bsdf: diffuse
    colour: {asset: 0.0, random: 0.0, procedural: 1.0, range: [0.05, 0.8]}
    texture:
      kinds: {noise: 2, stripes: 1, checks: 1}
      uv_scale: {uniform: [8, 24]}
      frequency: {uniform: [4, 12]}
    bump: {probability: 0.8, tilt_deg: {uniform: [5, 20]}, frequency: {uniform: [20, 60]},
           roughness: {uniform: [0.6, 1.2]}, uv_scale: {uniform: [4, 12]}}
