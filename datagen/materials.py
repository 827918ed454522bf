"""Material families: sample parameters per object, record them, and turn the record into a Mitsuba BSDF.

A colour parameter may be the string "asset": the object's own appearance (its texture, vertex colours or
base colour, per part) is used there, so scanned objects keep their look under any family that has a colour.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .assets import Part
from .spec import MaterialSpec

# material class per family (DESIGN.md: 1 diffuse, 2 specular, 3 transparent, 4 soft plastic, 5 hard plastic)
FAMILY_CLASS = {"diffuse": 1, "metal": 2, "plastic": 2, "glass": 3}
FAMILIES = (*FAMILY_CLASS, "asset")     # "asset": the asset's own default class, with its appearance
METALS = ("Al", "Cu", "Au", "Cr", "Ag")     # Mitsuba's built-in measured spectral IOR presets
ASSET = "asset"
COLOUR_KEYS = ("reflectance", "diffuse_reflectance", "specular_reflectance")
# fixed BSDFs of parts whose class is part of the asset (a blister's clear bubble), and of the "asset" family
CLASS_PRESETS = {
    3: {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.000277},
    4: {"type": "thindielectric", "int_ior": 1.45, "ext_ior": 1.000277},
    5: {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.02, "int_ior": 1.53, "ext_ior": 1.000277},
}


def _rgb(rng: np.random.Generator, lo: float = 0.05, hi: float = 0.9) -> list[float]:
    return [float(x) for x in rng.uniform(lo, hi, 3)]


def sample_material(family: str, rng: np.random.Generator, has_appearance: bool = False,
                    default_class: int = 1) -> MaterialSpec:
    """One random material of a family; every parameter goes into the record. Textured assets keep their look."""
    colour = ASSET if has_appearance else None
    if family == "asset":
        if default_class in CLASS_PRESETS:
            return MaterialSpec(family=family, material_class=default_class, bsdf=dict(CLASS_PRESETS[default_class]))
        if default_class == 2:
            bsdf = {"type": "roughplastic", "diffuse_reflectance": colour or _rgb(rng),
                    "alpha": float(rng.uniform(0.05, 0.2)), "int_ior": 1.49}
            return MaterialSpec(family=family, material_class=2, bsdf=bsdf)
        return MaterialSpec(family=family, material_class=1, bsdf={"type": "diffuse", "reflectance": colour or _rgb(rng)})
    if family == "diffuse":
        bsdf: dict[str, Any] = {"type": "diffuse", "reflectance": colour or _rgb(rng)}
    elif family == "metal":
        bsdf = {"type": "roughconductor", "material": METALS[int(rng.integers(len(METALS)))],
                "alpha": float(rng.uniform(0.02, 0.3))}
    elif family == "plastic":
        bsdf = {"type": "roughplastic", "diffuse_reflectance": colour or _rgb(rng),
                "alpha": float(rng.uniform(0.02, 0.25)), "int_ior": 1.49}
    elif family == "glass":
        bsdf = {"type": "dielectric", "int_ior": float(rng.uniform(1.45, 1.55)), "ext_ior": 1.000277}
    else:
        raise ValueError(f"unknown material family {family!r}; families are {sorted(FAMILIES)}")
    return MaterialSpec(family=family, material_class=FAMILY_CLASS[family], bsdf=bsdf)


def diffuse(color) -> MaterialSpec:
    return MaterialSpec(family="diffuse", material_class=1, bsdf={"type": "diffuse", "reflectance": [float(c) for c in color]})


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _appearance(part: Part | None, texture: Path | None) -> dict:
    """The Mitsuba texture for an "asset" colour on one part."""
    if texture is not None:
        return {"type": "bitmap", "filename": str(texture), "filter_type": "bilinear"}
    if part is not None and part.colors is not None:
        return {"type": "mesh_attribute", "name": "vertex_color"}
    base = part.base_color if part is not None else (0.7, 0.7, 0.7)
    return {"type": "rgb", "value": [float(x) for x in srgb_to_linear(base)]}


def part_class(material: MaterialSpec, part: Part | None) -> int:
    """Material class a part reports in ground truth: its own fixed class, else the object's."""
    return part.material_class if part is not None and part.material_class is not None else material.material_class


def to_mitsuba(material: MaterialSpec, part: Part | None = None, texture: Path | None = None) -> dict:
    """Mitsuba BSDF dict of a material record on one part (colours become RGB spectra, upsampled when spectral)."""
    if part is not None and part.material_class is not None and part.material_class != material.material_class:
        bsdf = dict(CLASS_PRESETS.get(part.material_class, material.bsdf))
    else:
        bsdf = dict(material.bsdf)
    for key in COLOUR_KEYS:
        if bsdf.get(key) == ASSET:
            bsdf[key] = _appearance(part, texture)
        elif key in bsdf and isinstance(bsdf[key], (list, tuple)):
            bsdf[key] = {"type": "rgb", "value": list(bsdf[key])}
    if bsdf["type"] in ("dielectric", "roughdielectric", "thindielectric"):
        return bsdf   # glass is two-sided by nature
    return {"type": "twosided", "bsdf": bsdf}   # open scans and thin walls are seen from both sides
