"""`datagen export sceneflow`: stereo scenes -> the FlyingThings3D part of SceneFlow, as RAFT-Stereo and
IGEV-Stereo read it (docs/formats.md, Scene Flow).

OUT/FlyingThings3D/frames_finalpass/{TRAIN,TEST}/A/{seq:04d}/{left,right}/0000.png   rgb.png (with barriers)
OUT/FlyingThings3D/frames_cleanpass/...                                              rgb_nobarrier.png (--cleanpass)
OUT/FlyingThings3D/disparity/{TRAIN,TEST}/A/{seq:04d}/{left,right}/0000.pfm          disparity.exr
One sequence per scene (or per crop with crops=True), one frame. The loaders find the right image and the
disparity by string replacement on the whole left path, so OUT itself must not contain those words.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from datagen.exporters.base import (
    ExportError,
    ExportSummary,
    Skip,
    Unit,
    barrier_free_rgb,
    read_channel,
    read_rgb,
    run_export,
    stereo_plan,
)
from datagen.exporters.pfm import pfm_bytes
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import write_png

FORBIDDEN_IN_OUT = ("left", "frames_finalpass", "frames_cleanpass", "disparity", ".png")
SPLITS = {"train": "TRAIN", "val": "TEST", "test": "TEST"}   # SceneFlow has no val: it validates on TEST


def check_out_path(out: Path) -> None:
    """The loaders do left.replace('left', 'right') and .replace(dstype, 'disparity').replace('.png', '.pfm') on
    the absolute path: any of those words in OUT would send them to files that do not exist."""
    for path in {os.path.abspath(out), os.path.realpath(out)}:
        bad = [w for w in FORBIDDEN_IN_OUT if w in path]
        if bad:
            raise ExportError(f"{path}: SceneFlow loaders rewrite every {', '.join(repr(w) for w in bad)} in the "
                              "image path; choose an output folder whose path contains none of "
                              + ", ".join(repr(w) for w in FORBIDDEN_IN_OUT))


def _plan(crops: bool, cleanpass: bool):
    return stereo_plan(crops, lambda vdir, spec: [schema.RGB, schema.DISPARITY]
                       + ([barrier_free_rgb(vdir, spec)] if cleanpass else []))


def _load(cleanpass: bool):
    def load(unit: Unit) -> dict:
        data = {}
        for side, v in zip(("left", "right"), unit.views):
            vdir = unit.folder / v
            disp = read_channel(vdir / schema.DISPARITY, schema.DISPARITY_CHANNEL)
            if not np.isfinite(disp).all() or (disp < 0).any():
                raise Skip(f"{v}/disparity.exr has non-finite or negative values")
            data[side] = {"frames_finalpass": read_rgb(vdir / schema.RGB), "disparity": disp}
            if cleanpass:
                data[side]["frames_cleanpass"] = read_rgb(vdir / barrier_free_rgb(vdir, unit.spec))
            if data[side]["frames_finalpass"].shape[:2] != disp.shape:
                raise Skip(f"{v}: rgb.png and disparity.exr differ in size")
        return data
    return load


def _write(sequences: dict):
    def write(out: Path, split: str, position: int, unit: Unit, data: dict, counts: dict) -> None:
        seq = f"{split}/A/{position:04d}"
        for side, arrays in data.items():
            for dstype, array in arrays.items():
                folder = out / "FlyingThings3D" / dstype / seq / side
                folder.mkdir(parents=True)
                if dstype == "disparity":
                    (folder / "0000.pfm").write_bytes(pfm_bytes(array))
                else:
                    write_png(folder / "0000.png", array)
        crop = unit.folder.name if unit.folder != unit.scene else None
        sequences[seq] = {"scene": unit.scene.name, "crop": crop}
    return write


def export_sceneflow(root: Path, out: Path, *, crops: bool = False, cleanpass: bool = False,
                     split: tuple[float, float, float] = (0.9, 0.1, 0.0), split_seed: int = 0,
                     progress=None) -> ExportSummary:
    check_out_path(out)
    sequences: dict[str, dict] = {}

    def finish(tmp: Path, counts: dict) -> None:
        (tmp / "sequences.json").write_text(json.dumps(sequences, indent=1) + "\n")

    return run_export(root, out, "sceneflow", plan=_plan(crops, cleanpass), load=_load(cleanpass),
                      write=_write(sequences), split=split, split_seed=split_seed, split_names=SPLITS,
                      readme=README.format(clean=CLEAN if cleanpass else ""), progress=progress, finish=finish,
                      options={"crops": crops, "cleanpass": cleanpass})


CLEAN = """- `FlyingThings3D/frames_cleanpass/.../{left,right}/0000.png`: the same views rendered without barriers
  (datagen `rgb_nobarrier.png`: bands and soft film removed, hard plastic kept, exactly the surfaces the disparity
  describes). RAFT-Stereo
  trains on cleanpass and finalpass; IGEV on finalpass only.
"""

README = """# SceneFlow (FlyingThings3D) export (datagen)

RAFT-Stereo: `SceneFlowDatasets(root=OUT)` (its root is `datasets/` under the working directory: link it).
IGEV-Stereo: root `OUT/FlyingThings3D` (hard-coded `/data/sceneflow/` in its stereo_datasets.py: link it).
One sequence `A/{{seq:04d}}` per datagen scene (or per shelf crop when exported with `--crops`), one frame
`0000`. `sequences.json` maps each `SPLIT/A/seq` to its datagen scene (and crop). `TRAIN` and `TEST` are split
by scene with a fixed seed (`export.json`); a scene's crops share a split.

- `FlyingThings3D/frames_finalpass/{{TRAIN,TEST}}/A/{{seq}}/{{left,right}}/0000.png`: 8-bit sRGB RGB, datagen
  `{{view}}/rgb.png`: the scene as it is, barriers (elastic bands, packaging) included.
{clean}- `FlyingThings3D/disparity/{{TRAIN,TEST}}/A/{{seq}}/{{left,right}}/0000.pfm`: datagen `{{view}}/disparity.exr`
  ("D", pixels, d = fx * baseline / z), exactly: PFM `Pf` (one channel), little-endian float32, rows stored
  bottom to top. Left view: left (u, v) matches right (u - d, v); right view: right (u, v) matches left
  (u + d, v). Pixels where the ray hits nothing hold 0 (no loader reads a mask: they train toward 0).
  **The disparity is the ground-truth surface behind ignored barriers** (bands, soft film) for every image
  pass: in finalpass the image shows the barrier while the disparity does not. Hard plastic (tabletop shells)
  is solid in the disparity and rendered in both passes.
"""
