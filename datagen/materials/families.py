"""Drawing a material record from a family (recipes/families.py holds the families' models): colours, textures,
bumps, variants."""
from __future__ import annotations

from typing import Any

import numpy as np

from datagen.recipe.families import (
    CLASS_IDS,
    COLOUR_KEY,
    DIELECTRICS,
    EXT_IOR,
    NEUTRAL_METALS,
    TEXTURELESS_ALBEDO,
    BumpCfg,
    FamilyCfg,
    TextureCfg,
)
from datagen.spec.models import BumpSpec, MaterialSpec, TextureSpec


def _draw(value, rng: np.random.Generator):
    if isinstance(value, str):
        return value
    x = value.sample(rng)
    return x if isinstance(x, str) else (float(x) if np.ndim(x) == 0 else [float(v) for v in x])


def _weighted(options: dict[str, float], rng: np.random.Generator) -> str:
    names = sorted(options)
    p = np.array([options[n] for n in names], dtype=np.float64)
    return names[int(rng.choice(len(names), p=p / p.sum()))]


def _random_colour(rng: np.random.Generator, lo: float, hi: float) -> list[float]:
    return [float(x) for x in rng.uniform(lo, hi, 3)]


def _texture(cfg: TextureCfg, rng: np.random.Generator) -> TextureSpec:
    kind = _weighted(cfg.kinds, rng)
    palette = [[float(x) for x in rng.uniform(0.02, 0.95, 3)] for _ in range(3)]
    params: dict[str, Any] = {"colours": palette, "frequency": float(cfg.frequency.sample(rng)),
                              "grain": float(rng.uniform(0.0, 0.3))}
    if kind == "stripes":
        params["direction"] = [int(rng.integers(0, 3)), int(rng.integers(0, 3)) or 1]
        params["duty"] = float(rng.uniform(0.2, 0.8))
        params["frequency"] = float(max(1, round(params["frequency"])))
    elif kind == "checks":
        params["frequency"] = float(max(1, 2 * round(params["frequency"] / 2)))   # even: the tile stays seamless
    elif kind == "noise":
        params["roughness"] = float(rng.uniform(0.5, 1.5))
    return TextureSpec(kind=kind, seed=int(rng.integers(0, 2**31 - 1)), resolution=cfg.resolution,
                       uv_scale=float(cfg.uv_scale.sample(rng)), params=params)


def _bump(cfg: BumpCfg, rng: np.random.Generator) -> BumpSpec | None:
    if rng.uniform() >= cfg.probability:
        return None
    return BumpSpec(seed=int(rng.integers(0, 2**31 - 1)), resolution=cfg.resolution,
                    uv_scale=float(cfg.uv_scale.sample(rng)), tilt_deg=float(cfg.tilt_deg.sample(rng)),
                    params={"frequency": float(cfg.frequency.sample(rng)), "roughness": float(cfg.roughness.sample(rng))})


def sample_family(family: FamilyCfg, rng: np.random.Generator, *, variant: str | None = None,
                  has_appearance: bool = False, textureless: bool = False) -> MaterialSpec:
    """One material of a family. Draws happen in a fixed order whatever the outcome, so a scene's later objects
    do not change when one object's colour source does."""
    name = variant or _weighted({k: v.weight for k, v in family.variants.items()}, rng)
    cfg = family.variants[name]
    bsdf: dict[str, Any] = {"type": cfg.bsdf}
    for key in sorted(cfg.params):
        bsdf[key] = _draw(cfg.params[key], rng)
    if cfg.bsdf in DIELECTRICS:
        bsdf["ext_ior"] = EXT_IOR
    texture = None
    if cfg.colour is not None:
        sources = {"asset": cfg.colour.asset if has_appearance else 0.0, "random": cfg.colour.random,
                   "procedural": cfg.colour.procedural}
        source = _weighted(sources if sum(sources.values()) > 0 else {"random": 1.0}, rng)   # asset-only, none to use
        colour = _random_colour(rng, *cfg.colour.range)
        drawn_texture = _texture(cfg.texture, rng)
        if source == "asset":
            bsdf[COLOUR_KEY[cfg.bsdf]] = "asset"
        elif source == "procedural":
            bsdf[COLOUR_KEY[cfg.bsdf]] = "texture"
            texture = drawn_texture
        else:
            bsdf[COLOUR_KEY[cfg.bsdf]] = colour
    if cfg.tint is not None:
        tinted = rng.uniform() < cfg.tint.probability
        tint = _random_colour(rng, *cfg.tint.range)
        if tinted:
            bsdf["specular_transmittance"] = tint
    haze = _draw(cfg.haze, rng) if cfg.haze is not None else None
    haze_alpha = _draw(cfg.haze_alpha, rng) if cfg.haze_alpha is not None else None
    bump = _bump(cfg.bump, rng)
    material = MaterialSpec(family=family.name, variant=name, material_class=family.class_id, bsdf=bsdf,
                            texture=texture, bump=bump, haze=haze, haze_alpha=haze_alpha)
    return without_texture(material) if textureless else material


def without_texture(material: MaterialSpec) -> MaterialSpec:
    """The textureless look: no texture and no colour on non-transparent materials (bump and roughness stay)."""
    if material.material_class not in (CLASS_IDS["diffuse"], CLASS_IDS["specular"]):
        return material
    bsdf = dict(material.bsdf)
    key = COLOUR_KEY.get(bsdf["type"])
    if key is not None:
        bsdf[key] = list(TEXTURELESS_ALBEDO)
    if bsdf.get("material") is not None and bsdf["material"] not in NEUTRAL_METALS:
        bsdf["material"] = "Al"
    return material.model_copy(update={"bsdf": bsdf, "texture": None})
