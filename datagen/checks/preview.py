"""Contact sheets: per scene one PNG with RGB, colour-mapped depth, instance and material masks side by side (with
the paired render, depth_first and barrier mask in barrier scenes), and a sheet of its container crops."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from datagen import durable
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import checked_scene_json, complete_scenes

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


def _tiles(vdir: Path) -> list[tuple[str, np.ndarray]]:
    """(label, image) of a view: RGB (and without barriers), depth (and depth_first, the barrier mask), masks."""
    depth = read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL]
    tiles = [("rgb", read_png(vdir / schema.RGB)[..., :3])]
    if (vdir / schema.RGB_NOBARRIER).is_file():
        tiles.append(("rgb without barrier", read_png(vdir / schema.RGB_NOBARRIER)[..., :3]))
    tiles.append(("depth (near=bright)", colour_depth(depth)))
    if (vdir / schema.DEPTH_FIRST).is_file():
        tiles.append(("depth_first", colour_depth(read_exr(vdir / schema.DEPTH_FIRST)[schema.DEPTH_CHANNEL], reference=depth)))
        mask = read_png(vdir / schema.BARRIER_MASK) > 0
        tiles.append(("barrier_mask", np.repeat(mask[..., None] * np.uint8(255), 3, axis=-1)))
    tiles += [("instance", colour_ids(read_png(vdir / schema.INSTANCE))),
              ("material", MATERIAL_COLOURS[np.clip(read_png(vdir / schema.MATERIAL), 0, 5)])]
    if (vdir / schema.DEPTH_SENSOR).is_file():   # holes (black) where a real sensor would have none
        tiles.append(("sensor depth (holes black)", colour_depth(read_exr(vdir / schema.DEPTH_SENSOR)[schema.DEPTH_CHANNEL], reference=depth)))
    return tiles


def _fit(image: Image.Image, row_height: int) -> Image.Image:
    if row_height < 256:     # tiny test renders are enlarged to ~256 px per row
        scale = 256 // row_height
        return image.resize((image.width * scale, image.height * scale), Image.NEAREST)
    if row_height > 384:     # large renders shrink to ~384 px per row
        shrink = -(-row_height // 384)
        return image.resize((image.width // shrink, image.height // shrink), Image.BOX)
    return image


def contact_sheet(scene: Path) -> Image.Image:
    spec = checked_scene_json(scene)
    rows, names = [], []
    for view in spec["views"]:
        tiles = _tiles(scene / view)
        names = [name for name, _ in tiles]
        rows.append(np.concatenate([t for _, t in tiles], axis=1))
    image = _fit(Image.fromarray(np.concatenate(rows, axis=0)), rows[0].shape[0])
    draw = ImageDraw.Draw(image)
    tile_w = image.width // len(names)
    for k, name in enumerate(names):
        draw.text((k * tile_w + 4, 4), name, fill=(255, 255, 255))
    return image


def crop_sheet(scene: Path, height: int = 192) -> Image.Image | None:
    """Every container crop of a scene's first view, with barriers (top) and without (bottom), `height` px tall."""
    spec = checked_scene_json(scene)
    columns = []
    for crop in spec.get("crops", []):
        vdir = scene / schema.CROPS / f"c{crop['container_id']:03d}" / crop["view"]
        pair = [read_png(vdir / name)[..., :3] for name in (schema.RGB, schema.RGB_NOBARRIER) if (vdir / name).is_file()]
        tile = Image.fromarray(np.concatenate(pair, axis=0))
        tile = tile.resize((max(1, round(tile.width * height * len(pair) / tile.height)), height * len(pair)), Image.BOX)
        ImageDraw.Draw(tile).text((4, 4), f"c{crop['container_id']} bands {crop['band_count']}", fill=(255, 255, 255))
        columns.append(np.asarray(tile))
    if not columns:
        return None
    return Image.fromarray(np.concatenate(columns, axis=1))


def write_previews(directory: Path) -> list[Path]:
    directory = Path(directory)
    out = directory / "previews"
    out.mkdir(exist_ok=True)
    durable.recover(out)   # temp files of a killed preview run
    paths = []
    for scene in complete_scenes(directory):
        path = out / f"{scene.name}.png"
        with durable.replacing(path) as f:
            contact_sheet(scene).save(f, format="PNG")
        paths.append(path)
        crops = crop_sheet(scene)
        if crops is not None:
            with durable.replacing(out / f"{scene.name}_crops.png") as f:
                crops.save(f, format="PNG")
    return paths
