"""`datagen export mono`: every view of every scene -> one folder of monocular-depth training data.

OUT/{split}/{scene:06d}_{view}/rgb.png, depth.npy, valid.png, camera.json (+ rgb_nobarrier.png, depth_first.npy
in scenes with barriers). Plain .npy / .png so any data loader reads it without OpenEXR.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from datagen.exporters.base import ExportSummary, Skip, Unit, read_channel, read_rgb, run_export, view_units
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import write_png

SPLITS = {"train": "train", "val": "val", "test": "test"}


def _plan(scene: Path, spec: dict) -> list[Unit]:
    barriers = bool(spec.get("barriers"))
    needed = [schema.CAMERA_JSON, schema.RGB, schema.DEPTH] + ([schema.RGB_NOBARRIER, schema.DEPTH_FIRST] if barriers else [])
    return view_units(scene, spec, needed)


def _load(unit: Unit) -> dict:
    vdir = unit.folder / unit.views[0]
    data = {"rgb": read_rgb(vdir / schema.RGB), "depth": read_channel(vdir / schema.DEPTH, schema.DEPTH_CHANNEL)}
    if unit.spec.get("barriers"):
        data["rgb_nobarrier"] = read_rgb(vdir / schema.RGB_NOBARRIER)
        data["depth_first"] = read_channel(vdir / schema.DEPTH_FIRST, schema.DEPTH_CHANNEL)
    if any(a.shape[:2] != data["depth"].shape for a in data.values()):
        raise Skip(f"{unit.views[0]}: images and depth differ in size")
    return data


def _write(nobarrier: bool):
    def write(out: Path, split: str, position: int, unit: Unit, data: dict, counts: dict) -> None:
        folder = out / split / unit.name
        folder.mkdir(parents=True)
        write_png(folder / "rgb.png", data["rgb_nobarrier"] if nobarrier and "rgb_nobarrier" in data else data["rgb"])
        np.save(folder / "depth.npy", data["depth"])
        write_png(folder / "valid.png", (data["depth"] > 0).astype(np.uint8))
        if "rgb_nobarrier" in data:
            write_png(folder / "rgb_nobarrier.png", data["rgb_nobarrier"])
            np.save(folder / "depth_first.npy", data["depth_first"])
        shutil.copyfile(unit.folder / unit.views[0] / schema.CAMERA_JSON, folder / "camera.json")
    return write


def export_mono(root: Path, out: Path, *, nobarrier: bool = False,
                split: tuple[float, float, float] = (0.95, 0.05, 0.0), split_seed: int = 0,
                progress=None) -> ExportSummary:
    source = ("`{view}/rgb_nobarrier.png` in scenes with barriers (`--nobarrier`), else `{view}/rgb.png`"
              if nobarrier else "`{view}/rgb.png` (barriers included)")
    return run_export(root, out, "mono", plan=_plan, load=_load, write=_write(nobarrier), split=split,
                      split_seed=split_seed, split_names=SPLITS, progress=progress, options={"nobarrier": nobarrier},
                      readme=README.format(rgb=source))


README = """# Monocular depth export (datagen)

One folder per view: `{{split}}/{{scene:06d}}_{{view}}/` (views `left`/`right`, `view0`..`view5` or `cam0`).
Splits `train/`, `val/`, `test/` are by scene with a fixed seed (`export.json`): a scene's views share a split.

- `rgb.png`: 8-bit sRGB RGB, from datagen {rgb}.
- `depth.npy`: float32 H x W, planar z-depth in metres, from `{{view}}/depth.exr` ("Z") unchanged; 0 = no hit.
  It is the ground-truth surface: behind ignored barriers (elastic bands, soft film), at hard plastic.
- `valid.png`: uint8 0/1 = depth > 0.
- `camera.json`: copied from `{{view}}/camera.json` (K 3x3 px, world_to_camera 4x4, width, height; stereo
  views also baseline in metres and stereo_pair).
- Scenes with barriers (shelf bands, tabletop packaging) add `rgb_nobarrier.png` (8-bit sRGB, the same view
  rendered without barriers, from `{{view}}/rgb_nobarrier.png`) and `depth_first.npy` (float32 metres, z of the
  first surface of any kind, barriers included, from `{{view}}/depth_first.exr`). With `--nobarrier`,
  `rgb.png` and `rgb_nobarrier.png` hold the same image.
"""
