# Thick clear polymer (clamshells, blister bubbles, tote lids): PMMA to polycarbonate (IOR 1.49-1.59), a
# slightly rough surface, now and then a faint tint.
name: hard_plastic
material_class: hard_plastic
description: thick clear polymer, IOR 1.49-1.59, slight roughness
variants:
  clear:
    bsdf: roughdielectric
    params:
      int_ior: {uniform: [1.49, 1.59]}
      alpha: {uniform: [0.002, 0.03]}
      distribution: ggx
    tint: {probability: 0.2, range: [0.8, 1.0]}
