"""`datagen export crestereo`: stereo scenes -> the flat CREStereo layout (docs/formats.md, CREStereo).

OUT/{split}/{scene:06d}[_c{id:03d}]_left.jpg, _right.jpg, _left.disp.png, _right.disp.png
The loader globs `**/*_left.jpg` and finds the rest by the name before the last '_'. Every sample needs the
right disparity too: it swaps and mirrors half of the pairs.
"""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from PIL import Image

from datagen.exporters.base import (
    ExportSummary,
    Skip,
    Unit,
    barrier_free_rgb,
    read_channel,
    read_rgb,
    run_export,
    stereo_plan,
)
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import write_png

DISP_SCALE = 32            # CREStereo reads cv2.imread(IMREAD_UNCHANGED) / 32
JPEG_QUALITY = 95
SPLITS = {"train": "train", "val": "val", "test": "test"}


def disparity_png(disp: np.ndarray) -> tuple[np.ndarray, int]:
    """uint16 round(d * 32), 0 = invalid, and how many valid pixels did not fit (d >= 65535.5 / 32, i.e. every
    d >= 2048 and the last 1/64 px below it; also non-finite values): those are set to 0."""
    scaled = np.rint(np.where(np.isfinite(disp), disp, 0.0) * DISP_SCALE)
    over = ~np.isfinite(disp) | (scaled > np.iinfo(np.uint16).max)
    return np.where(over | (scaled < 0), 0, scaled).astype(np.uint16), int(over.sum())


def _jpeg(rgb: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(rgb, mode="RGB").save(buffer, format="JPEG", quality=JPEG_QUALITY)
    return buffer.getvalue()


def _plan(crops: bool, nobarrier: bool):
    return stereo_plan(crops, lambda vdir, spec: [barrier_free_rgb(vdir, spec) if nobarrier else schema.RGB,
                                                  schema.DISPARITY])


def _load(nobarrier: bool):
    def load(unit: Unit) -> dict:
        data = {}
        for side, v in zip(("left", "right"), unit.views):
            vdir = unit.folder / v
            rgb = read_rgb(vdir / (barrier_free_rgb(vdir, unit.spec) if nobarrier else schema.RGB))
            disp = read_channel(vdir / schema.DISPARITY, schema.DISPARITY_CHANNEL)
            if rgb.shape[:2] != disp.shape:
                raise Skip(f"{v}: image and disparity.exr differ in size")
            data[side] = (rgb, disp)
        return data
    return load


def write(out: Path, split: str, position: int, unit: Unit, data: dict, counts: dict) -> None:
    folder = out / split
    folder.mkdir(exist_ok=True)
    for side, (rgb, disp) in data.items():
        (folder / f"{unit.name}_{side}.jpg").write_bytes(_jpeg(rgb))
        png, dropped = disparity_png(disp)
        write_png(folder / f"{unit.name}_{side}.disp.png", png)
        counts["disparity_pixels_dropped"] = counts.get("disparity_pixels_dropped", 0) + dropped


def export_crestereo(root: Path, out: Path, *, crops: bool = False, nobarrier: bool = False,
                     split: tuple[float, float, float] = (0.95, 0.05, 0.0), split_seed: int = 0,
                     progress=None) -> ExportSummary:
    return run_export(root, out, "crestereo", plan=_plan(crops, nobarrier), load=_load(nobarrier), write=write,
                      split=split, split_seed=split_seed, split_names=SPLITS, progress=progress,
                      readme=README.format(image="`{view}/rgb_nobarrier.png` (barriers removed)" if nobarrier
                                           else "`{view}/rgb.png` (barriers included)"),
                      options={"crops": crops, "nobarrier": nobarrier})


README = """# CREStereo export (datagen)

CREStereo: `CREStereoDataset(OUT)` (or one split folder): it globs `**/*_left.jpg`. Splits `train/`, `val/`,
`test/` are by scene with a fixed seed (`export.json`). One sample per datagen scene, named `{{scene:06d}}`,
or per shelf crop (`--crops`), named `{{scene:06d}}_c{{container:03d}}` (cut from `crops/cNNN/`).

- `{{name}}_left.jpg`, `{{name}}_right.jpg`: JPEG quality 95, 3-channel 8-bit sRGB, from datagen {image}.
- `{{name}}_left.disp.png`, `{{name}}_right.disp.png`: single-channel 16-bit PNG = round(disparity * 32), i.e.
  pixels in 1/32 px steps (read: `cv2.imread(path, cv2.IMREAD_UNCHANGED) / 32`), 0 = invalid (no hit). From
  datagen `{{view}}/disparity.exr` (d = fx * baseline / z > 0). The left disparity maps left (u, v) to right
  (u - d, v); the right one maps right (u, v) to left (u + d, v). Disparities too large for 16 bits
  (>= 2047.98 px) are set to 0; `export.json` counts them (`disparity_pixels_dropped`). The disparity is the
  ground-truth surface behind ignored barriers (bands, soft film), whichever image is exported.
"""
