# Glass and clear liquids' containers: smooth or rough (frosted) dielectrics, IOR from water (1.33) to dense
# glass (1.6), sometimes tinted (a per-crossing transmittance; the `path` integrator has no media).
name: transparent
material_class: transparent
description: smooth and rough dielectrics, IOR 1.33-1.6, optional tint and hammered-glass bump
variants:
  smooth:
    weight: 0.6
    bsdf: dielectric
    params: {int_ior: {uniform: [1.33, 1.6]}}
    tint: {probability: 0.3, range: [0.6, 1.0]}
    bump: {probability: 0.15, tilt_deg: {uniform: [1, 5]}, frequency: {uniform: [4, 16]}}
  rough:
    weight: 0.4
    bsdf: roughdielectric
    params:
      int_ior: {uniform: [1.33, 1.6]}
      alpha: {uniform: [0.02, 0.2]}
      distribution: ggx
    tint: {probability: 0.3, range: [0.6, 1.0]}
