"""A warehouse's concrete floor: one seamless metre of mottle, aggregate grain and stains around the floor's drawn
colour, repeated across the floor (the render repeats it through the bitmap's uv transform, so a 10 m floor
costs one 1024-pixel tile, 1 mm a pixel). A plain floor is one flat colour: a stereo matcher has nothing to
match there, and no warehouse floor looks like it.
"""
from __future__ import annotations

import numpy as np

from datagen.materials.textures import fractal_noise, srgb_to_linear
from datagen.spec.models import MaterialSpec, TextureSpec

CONCRETE = "concrete"
TILE_METRES = 1.0
RESOLUTION = 1024


def linear_to_srgb(c) -> list[float]:
    """sRGB numbers of a linear colour, as texture params hold them (scene_dir/imageio.to_srgb8 encodes the same
    way; the package layout keeps materials and scene_dir from importing each other)."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return [float(x) for x in np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)]


def concrete_material(colour, rng: np.random.Generator, half_extent: float) -> MaterialSpec:
    """The floor's material: `colour` (linear RGB, the recipe's floor colour) as mottled concrete."""
    texture = TextureSpec(kind=CONCRETE, seed=int(rng.integers(0, 2**31 - 1)), resolution=RESOLUTION,
                          uv_scale=2.0 * half_extent / TILE_METRES,
                          params={"colours": [linear_to_srgb(colour)], "mottle": float(rng.uniform(0.08, 0.16)),
                                  "grain": float(rng.uniform(0.08, 0.16)), "stains": float(rng.uniform(0.0, 0.4))})
    return MaterialSpec(family="floor", variant=CONCRETE, material_class=1,
                        bsdf={"type": "diffuse", "reflectance": "texture"}, texture=texture)


def concrete_image(params: dict, seed: int, size: int) -> np.ndarray:
    """size x size x 3 linear RGB of one seamless metre of floor."""
    rng = np.random.default_rng(seed)
    base = srgb_to_linear(params["colours"][0]).astype(np.float32)
    mottle = _standard(fractal_noise(rng, size, 3.0))                  # trowel and wear patches, ~30 cm
    grain = _standard(fractal_noise(rng, size, 150.0, roughness=0.3))  # sand and aggregate, a few mm
    specks = _standard(fractal_noise(rng, size, 300.0, roughness=0.0)) > 2.0   # dark stones, ~2 % of the surface
    stain = np.clip((fractal_noise(rng, size, 2.0) - 0.6) / 0.4, 0.0, 1.0)     # oil and tyre stains, sparse
    shade = (1.0 + params["mottle"] * mottle) * (1.0 + params["grain"] * grain) * (1.0 - 0.35 * specks)
    shade *= 1.0 - params["stains"] * stain
    return np.clip(base[None, None, :] * shade[..., None], 0.0, 1.0).astype(np.float32)


def _standard(noise: np.ndarray) -> np.ndarray:
    """Noise rescaled to mean 0 and standard deviation 1, so a parameter is the relative spread it causes."""
    return (noise - noise.mean()) / (noise.std() + 1e-12)
