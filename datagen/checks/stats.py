"""`datagen stats DIR`: what a dataset holds, in numbers (stats.json) and key histograms (stats.png)."""
from __future__ import annotations

import io
import json
from collections import Counter
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from datagen import durable
from datagen.materials.spectra import SRGB_LUMINANCE
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import checked_scene_json, complete_scenes
from datagen.spec.models import MATERIAL_CLASSES

DEPTH_BINS = np.linspace(0.0, 3.0, 31)      # m
OCCUPANCY_BINS = np.linspace(0.0, 1.0, 11)  # volume share of a compartment
BRIGHTNESS_BINS = np.linspace(0, 256, 33)   # 8-bit luminance


def dataset_stats(root: Path) -> dict:
    scenes = complete_scenes(root)
    categories, materials, families, barriers = Counter(), Counter(), Counter(), Counter()
    pixel_material = np.zeros(6, dtype=np.int64)
    depth_hist = np.zeros(len(DEPTH_BINS) - 1, dtype=np.int64)
    bright_hist = np.zeros(len(BRIGHTNESS_BINS) - 1, dtype=np.int64)
    barrier_px = total_px = valid_px = views = 0
    depth_min, depth_max = np.inf, 0.0
    per_compartment, occupancy = [], []
    for scene in scenes:
        spec = checked_scene_json(scene)
        counts, occ = _compartments(spec)
        per_compartment += counts
        occupancy += occ
        for obj in spec["objects"]:
            if obj.get("role", "item") == "item":
                categories[obj["category"]] += 1
                materials[MATERIAL_CLASSES[obj["material_class"]]] += 1
                families[obj["material"]["family"]] += 1
        for barrier in spec.get("barriers", []):
            barriers[barrier.get("kind", "barrier")] += 1
        for view in spec["views"]:
            vdir = scene / view
            views += 1
            depth = read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL]
            valid = depth > 0
            total_px += depth.size
            valid_px += int(valid.sum())
            if valid.any():
                depth_min, depth_max = min(depth_min, float(depth[valid].min())), max(depth_max, float(depth[valid].max()))
            depth_hist += np.histogram(depth[valid], bins=DEPTH_BINS)[0]
            material = read_png(vdir / schema.MATERIAL)
            pixel_material += np.bincount(material.ravel(), minlength=6)[:6]
            if (vdir / schema.BARRIER_MASK).is_file():
                barrier_px += int((read_png(vdir / schema.BARRIER_MASK) > 0).sum())
            rgb = read_png(vdir / schema.RGB)[..., :3].astype(np.float64)
            bright_hist += np.histogram(rgb @ SRGB_LUMINANCE, bins=BRIGHTNESS_BINS)[0]
    return {
        "scenes": len(scenes), "views": views,
        "items_per_category": dict(sorted(categories.items())),
        "items_per_material_class": dict(sorted(materials.items())),
        "items_per_material_family": dict(sorted(families.items())),
        "barriers_per_type": dict(sorted(barriers.items())),
        "compartments": _compartment_stats(per_compartment, occupancy),
        "pixel_share_per_material_class": {MATERIAL_CLASSES[k]: float(pixel_material[k] / max(total_px, 1))
                                           for k in range(6)},
        "pixel_share_transparent": float(pixel_material[3] / max(total_px, 1)),
        "pixel_share_barrier": float(barrier_px / max(total_px, 1)),
        "valid_depth_share": float(valid_px / max(total_px, 1)),
        "depth_range_m": [float(depth_min) if valid_px else 0.0, float(depth_max)],
        "depth_histogram": {"bins_m": DEPTH_BINS.tolist(), "counts": depth_hist.tolist()},
        "brightness_histogram": {"bins": BRIGHTNESS_BINS.tolist(), "counts": bright_hist.tolist()},
    }


def _compartments(spec: dict) -> tuple[list[int], list[float]]:
    """Items in each container of a scene (shelf compartments, totes) and each one's recorded occupancy."""
    containers = spec.get("containers", [])
    items = Counter(o.get("container_id") for o in spec["objects"] if o.get("role", "item") == "item")
    return [items.get(c["container_id"], 0) for c in containers], [float(c["occupancy"]) for c in containers]


def _compartment_stats(counts: list[int], occupancy: list[float]) -> dict:
    """Items per compartment (distribution, mean over the non-empty ones, empty share) and occupancy."""
    n = np.asarray(counts, dtype=np.int64)
    occ = np.asarray(occupancy, dtype=np.float64)
    filled = n[n > 0]
    return {
        "count": int(n.size),
        "empty_share": float((n == 0).mean()) if n.size else 0.0,
        "items_per_compartment_histogram": np.bincount(n).tolist() if n.size else [],
        "mean_items_per_nonempty": float(filled.mean()) if filled.size else 0.0,
        "mean_items": float(n.mean()) if n.size else 0.0,
        "mean_occupancy": float(occ.mean()) if occ.size else 0.0,
        "occupancy_histogram": {"bins": OCCUPANCY_BINS.tolist(),
                                "counts": np.histogram(np.clip(occ, 0, 1), bins=OCCUPANCY_BINS)[0].tolist()},
    }


def _bars(draw: ImageDraw.ImageDraw, box, title: str, labels: list[str], values: list[float], colour):
    x0, y0, x1, y1 = box
    draw.rectangle(box, outline=(90, 90, 90))
    draw.text((x0 + 6, y0 + 4), title, fill=(0, 0, 0))
    if not values:
        return
    top = max(values) or 1.0
    n = len(values)
    width = (x1 - x0 - 20) / n
    base = y1 - 22
    for k, (label, value) in enumerate(zip(labels, values)):
        left = x0 + 10 + k * width
        height = (base - y0 - 24) * value / top
        draw.rectangle((left + 1, base - height, left + width - 1, base), fill=colour)
        if n <= 12:
            draw.text((left + 1, base + 4), label[: max(3, int(width // 6))], fill=(0, 0, 0))


def stats_png(stats: dict) -> Image.Image:
    image = Image.new("RGB", (960, 830), (255, 255, 255))
    draw = ImageDraw.Draw(image)
    shares = stats["pixel_share_per_material_class"]
    _bars(draw, (10, 10, 470, 270), "pixel share per material class", list(shares), list(shares.values()), (60, 120, 200))
    cats = stats["items_per_category"]
    _bars(draw, (490, 10, 950, 270), f"items per category ({sum(cats.values())})", list(cats), list(cats.values()),
          (200, 120, 60))
    d = stats["depth_histogram"]
    _bars(draw, (10, 290, 470, 550), f"depth histogram 0-{d['bins_m'][-1]:.0f} m (valid pixels)",
          [f"{b:.1f}" for b in d["bins_m"][:-1]], d["counts"], (80, 160, 90))
    b = stats["brightness_histogram"]
    _bars(draw, (490, 290, 950, 550), "rgb.png brightness histogram (0-255)", [str(int(x)) for x in b["bins"][:-1]],
          b["counts"], (120, 120, 120))
    c = stats["compartments"]
    hist = c["items_per_compartment_histogram"]
    _bars(draw, (10, 560, 470, 820), f"items per compartment ({c['count']}; empty {100 * c['empty_share']:.0f} %, "
          f"mean of non-empty {c['mean_items_per_nonempty']:.1f})", [str(k) for k in range(len(hist))], hist,
          (150, 90, 160))
    o = c["occupancy_histogram"]
    _bars(draw, (490, 560, 950, 820), f"compartment occupancy (volume share; mean {c['mean_occupancy']:.2f})",
          [f"{x:.1f}" for x in o["bins"][:-1]], o["counts"], (90, 150, 150))
    return image


def write_stats(root: Path, out: Path | None = None) -> tuple[dict, Path, Path]:
    stats = dataset_stats(root)
    out = Path(out or root)
    out.mkdir(parents=True, exist_ok=True)
    json_path, png_path = out / "stats.json", out / "stats.png"
    durable.write_text(json_path, json.dumps(stats, indent=1) + "\n")
    buffer = io.BytesIO()
    stats_png(stats).save(buffer, format="PNG")
    durable.write_bytes(png_path, buffer.getvalue())
    return stats, json_path, png_path
