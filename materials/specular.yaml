# Shiny surfaces: rough conductors with Mitsuba's measured spectral IOR (Ni_palik stands in for steel, which
# Mitsuba has no data for) and glossy plastics (a diffuse base under a smooth or rough dielectric coating).
name: specular
material_class: specular
description: rough conductors with measured spectral IOR; glossy coated plastics
variants:
  conductor:
    weight: 0.5
    bsdf: roughconductor
    params:
      material: {choice: [Al, Cu, Au, Cr, Ag, Ni_palik, W, Rh]}
      alpha: {uniform: [0.01, 0.35]}
      distribution: ggx
    bump: {probability: 0.4, tilt_deg: {uniform: [1, 10]}, frequency: {uniform: [6, 40]},
           uv_scale: {uniform: [1, 3]}}
  glossy_plastic:
    weight: 0.5
    bsdf: roughplastic
    params:
      alpha: {uniform: [0.01, 0.3]}
      int_ior: {uniform: [1.45, 1.6]}
      distribution: ggx
    colour: {asset: 0.4, random: 0.3, procedural: 0.3, range: [0.03, 0.85]}
    texture:
      kinds: {noise: 1, stripes: 1, checks: 1, label: 1}
      uv_scale: {uniform: [1, 4]}
      frequency: {uniform: [3, 16]}
    bump: {probability: 0.4, tilt_deg: {uniform: [1, 10]}, frequency: {uniform: [6, 40]},
           uv_scale: {uniform: [1, 3]}}
