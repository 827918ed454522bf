"""`datagen export completion`: every view -> RGB, dense ground truth and sparse depth seeds (about 1 % of the
valid pixels) for depth-completion training.

OUT/{split}/{scene:06d}_{view}/rgb.png, depth_gt.npy, seeds.npy, sparse_depth.npy, sparse_depth.png, camera.json
Seeds are drawn per view from SeedSequence(seed, spawn_key=(scene index, view number)): the same seed gives the
same seeds whatever else is in the dataset or the export.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from datagen.exporters.base import (
    ExportError,
    ExportSummary,
    Skip,
    Unit,
    read_channel,
    read_rgb,
    run_export,
    view_units,
)
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import write_png

PATTERNS = ("uniform", "lines")
SPLITS = {"train": "train", "val": "val", "test": "test"}
MM_MAX = np.iinfo(np.uint16).max


def uniform_seeds(valid: np.ndarray, density: float, rng: np.random.Generator) -> np.ndarray:
    """round(density * valid count) distinct valid pixels, uniformly at random: flat indices, sorted."""
    flat = np.flatnonzero(valid)
    n = min(len(flat), round(density * len(flat)))
    return np.sort(rng.choice(flat, size=n, replace=False))


def line_seeds(valid: np.ndarray, density: float, rng: np.random.Generator, step: int | None = None) -> np.ndarray:
    """Sensor-like: every step-th row (a random first row) is a scan line, and along the scan lines the valid
    pixels are taken at even spacing (random phase) so the total is round(density * valid count). The default
    step, round(1 / sqrt(density)), spaces points about equally along and across lines; it is halved until the
    scan lines hold enough valid pixels."""
    n = round(density * int(valid.sum()))
    step = step or max(1, round(1 / np.sqrt(density)))
    while True:
        rows = np.arange(rng.integers(step), valid.shape[0], step)
        mask = np.zeros_like(valid)
        mask[rows] = valid[rows]
        on_lines = np.flatnonzero(mask)          # row-major: along each scan line, then the next line
        if len(on_lines) >= n or step == 1:
            break
        step = max(1, step // 2)
    n = min(n, len(on_lines))
    if n == 0:
        return on_lines[:0]
    picks = np.floor((np.arange(n) + rng.random()) * len(on_lines) / n).astype(np.int64)
    return on_lines[np.minimum(picks, len(on_lines) - 1)]


def seeds_for(depth: np.ndarray, density: float, pattern: str, rng: np.random.Generator,
              line_step: int | None = None) -> np.ndarray:
    """N x 3 float32 (row, col, depth in metres) of the chosen valid pixels."""
    valid = depth > 0
    flat = uniform_seeds(valid, density, rng) if pattern == "uniform" else line_seeds(valid, density, rng, line_step)
    rows, cols = np.unravel_index(flat, depth.shape)
    return np.stack([rows, cols, depth[rows, cols]], axis=1).astype(np.float32)


def _plan(scene: Path, spec: dict) -> list[Unit]:
    return view_units(scene, spec, [schema.CAMERA_JSON, schema.RGB, schema.DEPTH])


def _load(unit: Unit) -> dict:
    vdir = unit.folder / unit.views[0]
    data = {"rgb": read_rgb(vdir / schema.RGB), "depth": read_channel(vdir / schema.DEPTH, schema.DEPTH_CHANNEL)}
    if data["rgb"].shape[:2] != data["depth"].shape:
        raise Skip(f"{unit.views[0]}: rgb.png and depth.exr differ in size")
    return data


def _write(density: float, pattern: str, seed: int, line_step: int | None):
    def write(out: Path, split: str, position: int, unit: Unit, data: dict, counts: dict) -> None:
        depth = data["depth"]
        view_number = list(unit.spec["views"]).index(unit.views[0])
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(unit.scene.name), view_number)))
        seeds = seeds_for(depth, density, pattern, rng, line_step)
        rows, cols = seeds[:, 0].astype(np.int64), seeds[:, 1].astype(np.int64)
        sparse = np.zeros_like(depth)
        sparse[rows, cols] = seeds[:, 2]
        mm = np.rint(sparse.astype(np.float64) * 1000)
        too_far = mm > MM_MAX
        folder = out / split / unit.name
        folder.mkdir(parents=True)
        write_png(folder / "rgb.png", data["rgb"])
        np.save(folder / "depth_gt.npy", depth)
        np.save(folder / "seeds.npy", seeds)
        np.save(folder / "sparse_depth.npy", sparse)
        write_png(folder / "sparse_depth.png", np.where(too_far, 0, mm).astype(np.uint16))
        shutil.copyfile(unit.folder / unit.views[0] / schema.CAMERA_JSON, folder / "camera.json")
        counts["seeds"] = counts.get("seeds", 0) + len(seeds)
        counts["valid_pixels"] = counts.get("valid_pixels", 0) + int((depth > 0).sum())
        counts["seeds_beyond_png_range"] = counts.get("seeds_beyond_png_range", 0) + int(too_far.sum())
    return write


def export_completion(root: Path, out: Path, *, density: float = 0.01, pattern: str = "uniform", seed: int = 0,
                      line_step: int | None = None, split: tuple[float, float, float] = (0.95, 0.05, 0.0),
                      split_seed: int = 0, progress=None) -> ExportSummary:
    if not 0 < density <= 1:
        raise ExportError(f"density must be in (0, 1], got {density}")
    if pattern not in PATTERNS:
        raise ExportError(f"unknown pattern {pattern!r}; patterns are {', '.join(PATTERNS)}")
    return run_export(root, out, "completion", plan=_plan, load=_load,
                      write=_write(density, pattern, seed, line_step), split=split, split_seed=split_seed,
                      split_names=SPLITS, progress=progress, readme=README,
                      options={"density": density, "pattern": pattern, "seed": seed, "line_step": line_step})


README = """# Depth completion export (datagen)

One folder per view: `{split}/{scene:06d}_{view}/`. Splits `train/`, `val/`, `test/` are by scene with a
fixed seed (`export.json`, which also records density, pattern and seed).

- `rgb.png`: 8-bit sRGB RGB, datagen `{view}/rgb.png` (barriers included).
- `depth_gt.npy`: float32 H x W, planar z in metres, datagen `{view}/depth.exr` ("Z") unchanged; 0 = no hit.
  The ground-truth surface: behind ignored barriers (bands, soft film), at hard plastic.
- `seeds.npy`: float32 N x 3, one row per seed: image row, image column (pixel indices, integers), depth in
  metres (= depth_gt at that pixel). Seeds lie only on valid pixels (depth_gt > 0); N = round(density x valid
  pixel count). Pattern `uniform`: distinct valid pixels drawn uniformly. Pattern `lines`: every k-th image row
  is a scan line (k = round(1/sqrt(density)) unless `--line-step`, halved if the lines hold too few valid
  pixels), sampled at even spacing along the lines, like a scanning sensor.
- `sparse_depth.npy`: float32 H x W, metres, the seeds' depths at their pixels, 0 = no seed.
- `sparse_depth.png`: uint16 H x W, the same in millimetres (round(z * 1000)), 0 = no seed (seeds beyond
  65.535 m would be 0 here; `export.json` counts them as `seeds_beyond_png_range`).
- `camera.json`: copied from datagen `{view}/camera.json` (K px, world_to_camera, width, height).
Seeds are drawn with numpy's Generator from SeedSequence(seed, spawn_key=(scene index, view number)).
"""
