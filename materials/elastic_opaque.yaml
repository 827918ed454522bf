# Opaque elastic bands: solid rubber straps (a coloured base under a glossy coating, with a rough lobe blended in:
# `haze` is that lobe's weight, `haze_alpha` its roughness) and woven elastic webbing (matte fabric, striped or
# printed, with a weave bump). Ignored barriers in ground truth like every band.
name: elastic_opaque
material_class: specular
description: opaque rubber and woven elastic straps, plain, striped or printed
variants:
  rubber:
    weight: 0.5
    bsdf: roughplastic
    params: {alpha: {uniform: [0.02, 0.08]}, int_ior: {uniform: [1.5, 1.55]}, distribution: ggx}
    haze: {uniform: [0.3, 0.7]}
    haze_alpha: {uniform: [0.25, 0.5]}
    colour: {random: 0.6, procedural: 0.4, range: [0.02, 0.7]}
    texture:
      kinds: {stripes: 2, label: 1}
      uv_scale: {uniform: [1, 3]}
      frequency: {uniform: [2, 6]}
  webbing:
    weight: 0.5
    bsdf: diffuse
    colour: {random: 0.4, procedural: 0.6, range: [0.02, 0.75]}
    texture:
      kinds: {stripes: 3, checks: 1, label: 1}
      uv_scale: {uniform: [1, 3]}
      frequency: {uniform: [2, 8]}
    bump: {probability: 1.0, tilt_deg: {uniform: [8, 18]}, frequency: {uniform: [20, 40]},
           roughness: {uniform: [0.6, 1.0]}, uv_scale: {uniform: [1, 2]}}
