"""Elastic bands across a shelf compartment's opening: how many, where, their stretch and their material.

A band is cut shorter than the opening it spans and stretched over it: `stretch` = stretched / relaxed length.
Rubber keeps its volume (Poisson's ratio 1/2), so under a uniaxial stretch s both its width and its thickness
shrink by 1/sqrt(s): width * thickness * length stays the relaxed band's. The bands then drape over any item
they would cut (geometry/band_drape.py)."""
from __future__ import annotations

import math

import numpy as np

from datagen.assets import Catalog
from datagen.layouts.items import item_material, pick
from datagen.recipe.models import Recipe
from datagen.spec.models import BarrierSpec, MaterialSpec

REF_THICKNESS = 0.001       # m of band at which a tinted band transmits exactly its sampled tint
EDGE_CLEARANCE = 0.005      # m between a band's edge and the compartment's floor or top


def stretched(relaxed_width: float, relaxed_thickness: float, stretch: float) -> tuple[float, float]:
    """(width, thickness) of a band stretched by `stretch` at constant volume: both shrink by 1/sqrt(stretch)."""
    if stretch <= 0:
        raise ValueError(f"a band's stretch is stretched / relaxed length, > 0, not {stretch}")
    k = 1.0 / math.sqrt(stretch)
    return relaxed_width * k, relaxed_thickness * k


def band_material(recipe: Recipe, thickness: float, rng: np.random.Generator) -> MaterialSpec:
    """A band material from shelf.bands.materials; a tint is the transmittance of REF_THICKNESS of band
    (Beer-Lambert), so a stretched, thinner band is paler."""
    material = item_material(recipe, pick(recipe.shelf.bands.materials, rng), rng, False, 4)
    tint = material.bsdf.get("specular_transmittance")
    if isinstance(tint, list):
        bsdf = dict(material.bsdf, specular_transmittance=[float(c) ** (thickness / REF_THICKNESS) for c in tint])
        material = material.model_copy(update={"bsdf": bsdf})
    return material


def cell_bands(recipe: Recipe, catalog: Catalog, lo: np.ndarray, hi: np.ndarray, front: float, container_id: int,
               layout: np.random.Generator, mats: np.random.Generator, first_id: int) -> list[BarrierSpec]:
    """Bands stretched across a compartment's opening (free space lo..hi), front_gap in front of its most forward
    scenery surface (y = front), at random heights; anchored at its sides."""
    cfg = recipe.shelf.bands
    bands = []
    length = float(hi[0] - lo[0])
    for _ in range(int(cfg.count.sample(layout))):
        relaxed_w, relaxed_t = float(cfg.relaxed_width.sample(layout)), float(cfg.relaxed_thickness.sample(layout))
        stretch = float(cfg.stretch.sample(layout))
        width, thickness = stretched(relaxed_w, relaxed_t, stretch)
        sag, bow, twist = float(cfg.sag.sample(layout)), float(cfg.bow.sample(layout)), float(cfg.twist_deg.sample(layout))
        low, high = lo[2] + width / 2 + sag + EDGE_CLEARANCE, hi[2] - width / 2 - EDGE_CLEARANCE
        if high <= low:
            continue
        z, y = layout.uniform(low, high), min(lo[1], 0.0, front) - cfg.front_gap
        material = band_material(recipe, thickness, np.random.default_rng(int(mats.integers(0, 2**63 - 1))))
        bands.append(BarrierSpec(
            instance_id=first_id + len(bands), kind="elastic_band", ignored=True, container_id=container_id,
            semantic_id=catalog.semantic_id("elastic_band"), material_class=material.material_class, material=material,
            params={"start": [float(lo[0]), float(y), float(z)], "end": [float(hi[0]), float(y), float(z)],
                    "width": width, "thickness": thickness, "relaxed_width": relaxed_w,
                    "relaxed_thickness": relaxed_t, "stretch": stretch, "relaxed_length": length / stretch,
                    "sag": sag, "bow": bow, "twist_deg": twist, "contacts": []}))
    return bands
