# Thin translucent film (poly bags, shrink wrap, elastic bands): a thin dielectric slab, which lets light
# through without bending it, optionally hazy (a rough-dielectric lobe blended in) and tinted. Two-sided by
# nature: both faces of a sheet scatter alike.
name: soft_plastic
material_class: soft_plastic
description: thin dielectric film, clear or hazy, optionally tinted
variants:
  clear:
    weight: 0.5
    bsdf: thindielectric
    params: {int_ior: {uniform: [1.4, 1.55]}}
    tint: {probability: 0.3, range: [0.75, 1.0]}
  hazy:
    weight: 0.5
    bsdf: thindielectric
    params: {int_ior: {uniform: [1.4, 1.55]}}
    haze: {uniform: [0.1, 0.6]}
    haze_alpha: {uniform: [0.1, 0.5]}
    tint: {probability: 0.3, range: [0.75, 1.0]}
