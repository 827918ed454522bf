# Matte (Lambertian) surfaces. The albedo is the object's own texture when it has one, else a random colour or
# a procedural texture (noise, stripes, checks, printed label); half of them get a bump map. Ranges follow
# ToteMVS's parametric material graph.
name: diffuse
material_class: diffuse
description: Lambertian albedo from the asset, a random colour or a procedural texture; optional bump
variants:
  matte:
    bsdf: diffuse
    colour: {asset: 0.4, random: 0.3, procedural: 0.3, range: [0.03, 0.85]}
    texture:
      kinds: {noise: 1, stripes: 1, checks: 1, label: 1}
      uv_scale: {uniform: [1, 4]}
      frequency: {uniform: [3, 16]}
    bump: {probability: 0.5, tilt_deg: {uniform: [5, 30]}, frequency: {uniform: [6, 40]},
           roughness: {uniform: [0.6, 1.4]}, uv_scale: {uniform: [1, 3]}}
