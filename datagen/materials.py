"""Material families: sample parameters per object, record them, and turn the record into a Mitsuba BSDF."""
from __future__ import annotations

from typing import Any

import numpy as np

from .spec import MaterialSpec

# material class per family (DESIGN.md: 1 diffuse, 2 specular, 3 transparent, 4 soft plastic, 5 hard plastic)
FAMILY_CLASS = {"diffuse": 1, "metal": 2, "plastic": 2, "glass": 3}
METALS = ("Al", "Cu", "Au", "Cr", "Ag")     # Mitsuba's built-in measured spectral IOR presets


def _rgb(rng: np.random.Generator, lo: float = 0.05, hi: float = 0.9) -> list[float]:
    return [float(x) for x in rng.uniform(lo, hi, 3)]


def sample_material(family: str, rng: np.random.Generator) -> MaterialSpec:
    """One random material of a family; every parameter goes into the record."""
    if family == "diffuse":
        bsdf: dict[str, Any] = {"type": "diffuse", "reflectance": _rgb(rng)}
    elif family == "metal":
        bsdf = {"type": "roughconductor", "material": METALS[int(rng.integers(len(METALS)))],
                "alpha": float(rng.uniform(0.02, 0.3))}
    elif family == "plastic":
        bsdf = {"type": "roughplastic", "diffuse_reflectance": _rgb(rng), "alpha": float(rng.uniform(0.02, 0.25)),
                "int_ior": 1.49}
    elif family == "glass":
        bsdf = {"type": "dielectric", "int_ior": float(rng.uniform(1.45, 1.55)), "ext_ior": 1.000277}
    else:
        raise ValueError(f"unknown material family {family!r}; families are {sorted(FAMILY_CLASS)}")
    return MaterialSpec(family=family, material_class=FAMILY_CLASS[family], bsdf=bsdf)


def diffuse(color) -> MaterialSpec:
    return MaterialSpec(family="diffuse", material_class=1, bsdf={"type": "diffuse", "reflectance": [float(c) for c in color]})


def to_mitsuba(material: MaterialSpec) -> dict:
    """Mitsuba BSDF dict of a material record (colours become RGB spectra, upsampled by the spectral variant)."""
    bsdf = dict(material.bsdf)
    for key in ("reflectance", "diffuse_reflectance", "specular_reflectance"):
        if key in bsdf and isinstance(bsdf[key], (list, tuple)):
            bsdf[key] = {"type": "rgb", "value": list(bsdf[key])}
    if bsdf["type"] in ("dielectric", "roughdielectric", "thindielectric"):
        return bsdf   # glass is two-sided by nature
    return {"type": "twosided", "bsdf": bsdf}   # open scans and thin walls are seen from both sides
