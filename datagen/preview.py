"""Contact sheets: per scene one PNG with RGB, colour-mapped depth, instance and material masks side by side."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from .imageio import read_exr, read_png

# viridis anchors: dark purple (far) -> yellow (near)
_VIRIDIS = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], dtype=np.float64)
MATERIAL_COLOURS = np.array([[0, 0, 0], [200, 200, 200], [230, 160, 40], [60, 160, 255], [220, 80, 200],
                             [80, 220, 120]], dtype=np.uint8)   # none, diffuse, specular, transparent, soft, hard


def colour_depth(depth: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Viridis colours, near = bright; `reference` (e.g. the exact depth) sets the range so two maps compare."""
    valid = depth > 0
    out = np.zeros(depth.shape + (3,), dtype=np.uint8)
    if not valid.any():
        return out
    ref = depth[valid] if reference is None or not (reference > 0).any() else reference[reference > 0]
    lo, hi = np.percentile(ref, [1, 99])
    t = 1.0 - np.clip((depth - lo) / max(hi - lo, 1e-9), 0, 1)     # near = bright
    x = t * (len(_VIRIDIS) - 1)
    k = np.clip(np.floor(x).astype(int), 0, len(_VIRIDIS) - 2)
    f = (x - k)[..., None]
    rgb = _VIRIDIS[k] * (1 - f) + _VIRIDIS[k + 1] * f
    out[valid] = rgb[valid].astype(np.uint8)
    return out


def colour_ids(ids: np.ndarray) -> np.ndarray:
    """A fixed, well-spread colour per id (golden-ratio hues); 0 stays black."""
    hue = (ids.astype(np.float64) * 0.618033988749895) % 1.0
    k = (hue * 6)[..., None]
    rgb = np.clip(np.abs(((k + np.array([0, 4, 2])) % 6) - 3) - 1, 0, 1)
    out = (60 + 195 * rgb).astype(np.uint8)
    out[ids == 0] = 0
    return out


def contact_sheet(scene: Path) -> Image.Image:
    spec = json.loads((scene / "scene.json").read_text())
    rows = []
    for view in spec["views"]:
        vdir = scene / view
        rgb = read_png(vdir / "rgb.png")[..., :3]
        depth = read_exr(vdir / "depth.exr")["Z"]
        tiles = [rgb, colour_depth(depth), colour_ids(read_png(vdir / "instance.png")),
                 MATERIAL_COLOURS[np.clip(read_png(vdir / "material.png"), 0, 5)]]
        if (vdir / "depth_sensor.exr").is_file():   # holes (black) where a real sensor would have none
            tiles.append(colour_depth(read_exr(vdir / "depth_sensor.exr")["Z"], reference=depth))
        rows.append(np.concatenate(tiles, axis=1))
    sheet = np.concatenate(rows, axis=0)
    image = Image.fromarray(sheet)
    row_height = rows[0].shape[0]
    if row_height < 256:     # tiny test renders are enlarged to ~256 px per row
        scale = 256 // row_height
        image = image.resize((sheet.shape[1] * scale, sheet.shape[0] * scale), Image.NEAREST)
    elif row_height > 384:   # large multi-view renders shrink to ~384 px per row
        shrink = -(-row_height // 384)
        image = image.resize((sheet.shape[1] // shrink, sheet.shape[0] // shrink), Image.BOX)
    draw = ImageDraw.Draw(image)
    names = ["rgb", "depth (near=bright)", "instance", "material"]
    if len(tiles) == 5:
        names.append("sensor depth (holes black)")
    tile_w = image.width // len(names)
    for k, name in enumerate(names):
        draw.text((k * tile_w + 4, 4), name, fill=(255, 255, 255))
    return image


def write_previews(directory: Path) -> list[Path]:
    directory = Path(directory)
    out = directory / "previews"
    out.mkdir(exist_ok=True)
    paths = []
    for scene in sorted((directory / "scenes").glob("[0-9]" * 6)):
        if not (scene / "scene.json").is_file():
            continue
        path = out / f"{scene.name}.png"
        tmp = out / f".tmp-{scene.name}.png"
        contact_sheet(scene).save(tmp, format="PNG")
        tmp.replace(path)
        paths.append(path)
    return paths
