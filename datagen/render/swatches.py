"""Swatch sheets: N materials drawn from one family, each on a sphere over a checkered floor, in one PNG grid.

The sheet is for people ("what does this family produce?"); the JSON beside it lists every drawn material,
tile by tile in reading order, so a surprising swatch can be traced to its parameters.
"""
from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from datagen import durable
from datagen.materials.families import sample_family
from datagen.recipe.families import FamilyCfg
from datagen.render.emitters import emission_dict, environment_dict
from datagen.render.materials import to_mitsuba
from datagen.render.objects import to_objects
from datagen.scene_dir.imageio import to_srgb8
from datagen.spec.models import EmissionSpec, EnvironmentSpec, MaterialSpec, TextureSpec

SPHERE_RADIUS = 0.1
# a fixed, neutral stage: a studio environment, a 5000 K bulb, a grey-and-white checkered floor
STAGE_ENVIRONMENT = EnvironmentSpec(type="studio", radiance=0.6, seed=7, params={
    "backdrop": 0.2, "softboxes": [
        {"elevation_deg": 45, "azimuth_deg": 60, "width_deg": 50, "height_deg": 30, "strength": 10},
        {"elevation_deg": 30, "azimuth_deg": 220, "width_deg": 40, "height_deg": 25, "strength": 6}]})
STAGE_LIGHT = EmissionSpec(spectrum="blackbody", radiance=40.0, temperature_k=5000.0)
FLOOR = MaterialSpec(family="swatch_floor", material_class=1, bsdf={"type": "diffuse", "reflectance": "texture"},
                     texture=TextureSpec(kind="checks", seed=0, resolution=256, uv_scale=4.0,
                                         params={"colours": [[0.35, 0.35, 0.35], [0.8, 0.8, 0.8]], "frequency": 8}))


def draw_materials(family: FamilyCfg, n: int, seed: int, variant: str | None = None,
                   textureless: bool = False) -> list[MaterialSpec]:
    """n materials of a family; swatch k uses its own child seed, so n = 4 gives the first 4 of n = 16."""
    return [sample_family(family, np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(k,))),
                          variant=variant, textureless=textureless) for k in range(n)]


def swatch_scene(material: MaterialSpec, size: int, spp_max_depth: int = 16) -> dict:
    """The swatch's scene as plain data (objects.to_objects makes it Mitsuba's)."""
    r = SPHERE_RADIUS
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": spp_max_depth, "rr_depth": 8},
        "sensor": {"type": "perspective", "fov": 30, "fov_axis": "x",
                   "to_world": [["look_at", [0, -0.55, 0.32], [0, 0, r * 0.9], [0, 0, 1]]],
                   "film": {"type": "hdrfilm", "width": size, "height": size, "pixel_format": "rgb"},
                   "sampler": {"type": "independent"}},
        "environment": environment_dict(STAGE_ENVIRONMENT),
        "floor": {"type": "rectangle", "bsdf": to_mitsuba(FLOOR), "to_world": [["scale", [1.5, 1.5, 1]]]},
        "swatch": {"type": "sphere", "center": [0, 0, r], "radius": r, "bsdf": to_mitsuba(material)},
        "bulb": {"type": "sphere", "center": [0.4, -0.3, 0.9], "radius": 0.06,
                 "emitter": {"type": "area", "radiance": emission_dict(STAGE_LIGHT)}},
    }


def render_swatch(material: MaterialSpec, size: int, spp: int, seed: int = 0) -> np.ndarray:
    import mitsuba as mi

    scene = mi.load_dict(to_objects(swatch_scene(material, size)))
    return np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float32)[..., :3]


def _caption(material: MaterialSpec) -> str:
    b = material.bsdf
    bits = [material.variant or material.family, b.get("material", "")]
    if "alpha" in b:
        bits.append(f"a={b['alpha']:.2f}")
    if "int_ior" in b:
        bits.append(f"n={b['int_ior']:.2f}")
    if material.texture is not None:
        bits.append(material.texture.kind)
    if material.bump is not None:
        bits.append("bump")
    if material.haze:
        bits.append(f"haze={material.haze:.2f}")
    return " ".join(x for x in bits if x)


def sheet(tiles: list[np.ndarray], captions: list[str]) -> np.ndarray:
    """Tiles (sRGB uint8, all the same size) in a near-square grid, each captioned at its foot."""

    h, w, _ = tiles[0].shape
    cols = math.ceil(math.sqrt(len(tiles)))
    rows = math.ceil(len(tiles) / cols)
    canvas = Image.new("RGB", (cols * w, rows * h), (0, 0, 0))
    draw = ImageDraw.Draw(canvas)
    for k, (tile, text) in enumerate(zip(tiles, captions)):
        x, y = (k % cols) * w, (k // cols) * h
        canvas.paste(Image.fromarray(tile), (x, y))
        if h >= 64:
            draw.rectangle((x, y + h - 12, x + w, y + h), fill=(0, 0, 0))
            draw.text((x + 2, y + h - 12), text[: w // 5], fill=(255, 255, 255))
    return np.asarray(canvas)


def write_sheet(family: FamilyCfg, n: int, out: Path, *, seed: int = 0, size: int = 160, spp: int = 64,
                variant: str | None = None, textureless: bool = False) -> tuple[Path, Path]:
    """Render n swatches of a family into OUT/<family>.png and OUT/<family>.json; returns both paths."""
    materials = draw_materials(family, n, seed, variant, textureless)
    tiles = [to_srgb8(render_swatch(m, size, spp, seed=k), 1.0) for k, m in enumerate(materials)]
    image = sheet(tiles, [_caption(m) for m in materials])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    png, record = out / f"{family.name}.png", out / f"{family.name}.json"
    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    durable.write_bytes(png, buffer.getvalue())
    durable.write_bytes(record, (json.dumps({"family": family.name, "seed": seed, "variant": variant,
                                             "textureless": textureless, "columns": math.ceil(math.sqrt(n)),
                                             "materials": [m.model_dump(mode="json") for m in materials]},
                                            indent=1) + "\n").encode())
    return png, record
