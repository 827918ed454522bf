"""Built-in looks that are not sampled from a family: the "asset" family (a scan's own look), plain diffuse colours,
and the fixed BSDFs of parts whose class is part of the asset."""
from __future__ import annotations

from typing import Any

import numpy as np

from datagen.assets import Part
from datagen.recipe.families import EXT_IOR, TEXTURELESS_ALBEDO
from datagen.spec.models import MaterialSpec

ASSET = "asset"
TEXTURE = "texture"
# fixed BSDFs of parts whose class is part of the asset (a blister's clear bubble), and of the "asset" family
CLASS_PRESETS = {
    3: {"type": "dielectric", "int_ior": 1.5, "ext_ior": EXT_IOR},
    4: {"type": "thindielectric", "int_ior": 1.45, "ext_ior": EXT_IOR},
    5: {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.02, "int_ior": 1.53, "ext_ior": EXT_IOR},
}


def asset_material(rng: np.random.Generator, has_appearance: bool, default_class: int,
                   textureless: bool = False) -> MaterialSpec:
    """The "asset" family: the asset's own default class, with its own look (what the scan looks like)."""
    colour: Any = ASSET if has_appearance and not textureless else None
    if default_class in CLASS_PRESETS:
        return MaterialSpec(family=ASSET, material_class=default_class, bsdf=dict(CLASS_PRESETS[default_class]))
    random_colour = [float(x) for x in rng.uniform(0.05, 0.9, 3)]
    if textureless:
        random_colour = list(TEXTURELESS_ALBEDO)
    if default_class == 2:
        bsdf = {"type": "roughplastic", "diffuse_reflectance": colour or random_colour,
                "alpha": float(rng.uniform(0.05, 0.2)), "int_ior": 1.49}
        return MaterialSpec(family=ASSET, material_class=2, bsdf=bsdf)
    return MaterialSpec(family=ASSET, material_class=1, bsdf={"type": "diffuse", "reflectance": colour or random_colour})


def diffuse(color) -> MaterialSpec:
    return MaterialSpec(family="diffuse", material_class=1, bsdf={"type": "diffuse", "reflectance": [float(c) for c in color]})


def part_class(material: MaterialSpec, part: Part | None) -> int:
    """Material class a part reports in ground truth: its own fixed class, else the object's."""
    return part.material_class if part is not None and part.material_class is not None else material.material_class


