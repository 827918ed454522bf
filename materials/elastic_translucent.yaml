# Translucent elastic bands (latex or clear TPU strap): a thin dielectric slab, tinted in most (the rubber's own
# colour, per mm of band: thinner stretched bands are paler), glossy with a rough lobe blended in (the strap's
# matte skin). Ignored barriers in ground truth like every band.
name: elastic_translucent
material_class: soft_plastic
description: translucent rubber straps, coloured, glossy with a rough lobe
variants:
  tinted:
    weight: 0.75
    bsdf: thindielectric
    params: {int_ior: {uniform: [1.45, 1.55]}}
    haze: {uniform: [0.15, 0.5]}
    haze_alpha: {uniform: [0.15, 0.45]}
    tint: {probability: 1.0, range: [0.25, 0.95]}
  clear:
    weight: 0.25
    bsdf: thindielectric
    params: {int_ior: {uniform: [1.45, 1.55]}}
    haze: {uniform: [0.1, 0.4]}
    haze_alpha: {uniform: [0.1, 0.35]}
    tint: {probability: 0.3, range: [0.8, 1.0]}
