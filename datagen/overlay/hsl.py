"""The paper's band hue, saturation and lightness, done physically: the band's tint (its transmittance colour,
white when it has none) is given the drawn hue and saturation and its lightness scaled, before rendering, so
T and L carry the new colour through the band's real optics."""
from __future__ import annotations

import colorsys

import numpy as np

from datagen.overlay.config import HslCfg
from datagen.spec.models import MaterialSpec

TINT = "specular_transmittance"


def draw_hsl(cfg: HslCfg, rng: np.random.Generator) -> dict:
    return {"hue_deg": float(cfg.hue_deg.sample(rng)) % 360.0, "saturation": float(cfg.saturation.sample(rng)),
            "lightness": float(cfg.lightness.sample(rng))}


def tinted(material: MaterialSpec, draw: dict) -> MaterialSpec:
    """The material with its tint recoloured by a draw of draw_hsl; opaque bands (rubber, webbing: no
    transmittance to tint) keep the colour their family drew."""
    if material.bsdf.get("type") != "thindielectric":
        return material
    old = material.bsdf.get(TINT, [1.0, 1.0, 1.0])
    if not isinstance(old, (list, tuple)):      # a textured tint keeps its texture
        return material
    _, lightness, _ = colorsys.rgb_to_hls(*(float(c) for c in old))
    rgb = colorsys.hls_to_rgb(draw["hue_deg"] / 360.0, lightness * draw["lightness"], draw["saturation"])
    return material.model_copy(update={"bsdf": dict(material.bsdf, **{TINT: [float(min(max(c, 0.0), 1.0)) for c in rgb]})})
