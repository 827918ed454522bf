"""`datagen export mvsnet`: multi-view scenes -> the BlendedMVS / MVSNet layout MVSFormer and IterMVS read
(docs/formats.md, MVSNet).

layout "blendedmvs" (training):  OUT/{scan}/blended_images/{v:08d}.jpg, cams/{v:08d}_cam.txt, cams/pair.txt,
                                 rendered_depth_maps/{v:08d}.pfm; OUT/{scan}/{scan} -> . for MVSFormer's
                                 ROOT/{scan}/{scan}/{scan} nesting; OUT/{all,train,val,test}_list.txt
layout "eval" (testing):         OUT/mvsformer/{scan}/images, pair.txt, cams/ (and depth_gt/ with the PFMs)
                                 OUT/itermvs/{scan}/images, pair.txt, cams_1/ as relative links to the former
Each scan is written under a temp name, fsynced and swapped into place (datagen.durable.replace_dir); the lists
and README are written last. A run first cleans up what a killed one left (durable.recover).
"""
from __future__ import annotations

import io
import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from datagen import durable
from datagen.exporters.base import ExportError, split_scans
from datagen.exporters.pfm import pfm_bytes
from datagen.exporters.resize import fit
from datagen.exporters.view_selection import pair_scores, pair_txt
from datagen.scene_dir.reader import SceneFileError, View, checked_scene_json, complete_scenes, load_view

NDEPTHS = 192
DEPTH_MARGIN = 0.01       # depth_min / depth_max sit 1 % outside the view's nearest / farthest valid depth
JPEG_QUALITY = 95
LAYOUTS = ("blendedmvs", "eval")


@dataclass(frozen=True)
class MvsnetSummary:
    scans: list[str]
    skipped: list[str]
    splits: dict[str, list[str]]


def cam_txt(view: View) -> str:
    """{v:08d}_cam.txt: world-to-camera on lines 1-4, K on 7-9, `min interval 192 max` on line 11."""
    valid = view.depth[view.depth > 0]
    if valid.size == 0:
        raise ExportError(f"view {view.name} has no valid depth")
    d_min = float(valid.min()) * (1 - DEPTH_MARGIN)
    d_max = float(valid.max()) * (1 + DEPTH_MARGIN)
    rows = ["extrinsic", *(" ".join(f"{x:.10g}" for x in row) for row in view.world_to_camera), "",
            "intrinsic", *(" ".join(f"{x:.10g}" for x in row) for row in view.K), "",
            f"{d_min:.10g} {(d_max - d_min) / (NDEPTHS - 1):.10g} {NDEPTHS} {d_max:.10g}"]
    return "\n".join(rows) + "\n"


def _jpeg(rgb: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb[..., :3]), mode="RGB").save(buffer, format="JPEG", quality=JPEG_QUALITY)
    return buffer.getvalue()


MIN_VIEWS = 3      # a source view and two more: IterMVS trains only on views with 4 sources, MVSFormer pads


def _view_names(scene: Path) -> list[str]:
    """The views of a multi-view scene (ExportError for fewer, SceneFileError for a broken scene.json)."""
    names = checked_scene_json(scene)["views"]
    if len(names) < MIN_VIEWS:
        kind = "a stereo pair (export it with sceneflow or crestereo)" if len(names) == 2 else f"{len(names)} view(s)"
        raise ExportError(f"{scene}: {kind}; multi-view stereo needs at least {MIN_VIEWS} views")
    return names


def _views(scene: Path, names: list[str], size: tuple[int, int] | None) -> list[View]:
    views = [load_view(scene, n) for n in names]
    if size is not None:
        views = [_fitted(v, size) for v in views]
    return views


def _fitted(view: View, size: tuple[int, int]) -> View:
    rgb, depth, K = fit(view.rgb, view.depth, view.K, size)
    return View(view.name, K, view.world_to_camera, rgb, depth, view.instance, view.material)


def _write_scan(views: list[View], folder: Path, layout: str) -> None:
    images = folder / ("blended_images" if layout == "blendedmvs" else "images")
    depths = folder / ("rendered_depth_maps" if layout == "blendedmvs" else "depth_gt")
    cams = folder / "cams"
    for d in (images, depths, cams):
        d.mkdir(parents=True)
    for k, view in enumerate(views):
        (images / f"{k:08d}.jpg").write_bytes(_jpeg(view.rgb))
        (depths / f"{k:08d}.pfm").write_bytes(pfm_bytes(view.depth))
        (cams / f"{k:08d}_cam.txt").write_text(cam_txt(view))
    pairs = pair_txt(pair_scores(views))
    (cams / "pair.txt" if layout == "blendedmvs" else folder / "pair.txt").write_text(pairs)


def _itermvs_links(out: Path, scan: str) -> None:
    """IterMVS's custom eval wants cams_1/; MVSFormer's test loader must not see one next to cams/."""
    final = out / "itermvs" / scan
    final.parent.mkdir(parents=True, exist_ok=True)
    with durable.claimed_dir(durable.temp_path(final)) as tmp:
        for name, target in (("images", "images"), ("pair.txt", "pair.txt"), ("cams_1", "cams")):
            os.symlink(Path("..") / ".." / "mvsformer" / scan / target, tmp / name)
        durable.replace_dir(tmp, final)


def export_mvsnet(root: Path, out: Path, *, size: tuple[int, int] | None = None, layout: str = "blendedmvs",
                  split: tuple[float, float, float] = (0.95, 0.05, 0.0), split_seed: int = 0,
                  mvsformer_links: bool = True, progress=None) -> MvsnetSummary:
    if layout not in LAYOUTS:
        raise ExportError(f"unknown layout {layout!r}; layouts are {', '.join(LAYOUTS)}")
    scenes = complete_scenes(root)
    if not scenes:
        raise ExportError(f"{root}: no complete scene directories (scenes/NNNNNN/scene.json)")
    planned, skipped = {}, []
    for scene in scenes:      # every scene.json first: data none of it fits fails before anything is written
        try:
            planned[scene] = _view_names(scene)
        except (ExportError, SceneFileError) as e:
            skipped.append(f"{scene.name}: {e}")
    if not planned:
        raise ExportError(f"{root}: no scene could be exported: " + "; ".join(skipped))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for folder in (out, out / "mvsformer", out / "itermvs"):
        durable.recover(folder)
    scans = []
    for scene in (progress(list(planned)) if progress else planned):
        scan = scene.name
        views = _views(scene, planned[scene], size)
        parent = out if layout == "blendedmvs" else out / "mvsformer"
        parent.mkdir(exist_ok=True)
        tmp = durable.temp_path(parent / scan)
        try:
            with durable.claimed_dir(tmp):   # locked: a concurrent run's recover leaves it alone
                _write_scan(views, tmp, layout)
                if layout == "blendedmvs" and mvsformer_links:
                    os.symlink(".", tmp / scan)   # ROOT/{scan}/{scan}/{scan} resolves to ROOT/{scan}
                durable.replace_dir(tmp, parent / scan)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        if layout == "eval":
            _itermvs_links(out, scan)
        scans.append(scan)
    splits = split_scans(scans, split, split_seed)
    if layout == "blendedmvs":
        for name, members in (("all", sorted(scans)), *splits.items()):
            durable.write_text(out / f"{name}_list.txt", "".join(f"{s}\n" for s in members))
    else:
        for tree in ("mvsformer", "itermvs"):
            durable.write_text(out / tree / "test_list.txt", "".join(f"{s}\n" for s in sorted(scans)))
    durable.write_text(out / "export.json", json.dumps({"format": "mvsnet", "layout": layout, "size": size,
                                                        "split": list(split), "split_seed": split_seed,
                                                        "scans": len(scans), "skipped": skipped}, indent=1) + "\n")
    durable.write_text(out / "README.md", README[layout])
    return MvsnetSummary(scans, skipped, splits)


README = {"blendedmvs": """# MVSNet / BlendedMVS export (datagen)

Per scan (one datagen scene): `blended_images/{v:08d}.jpg` (3-channel JPEG), `cams/{v:08d}_cam.txt`
(world-to-camera on lines 1-4, K of the image as stored on lines 7-9, line 11 `depth_min interval 192
depth_max` with interval = (max - min) / 191, both 1 % outside the view's valid depths), `cams/pair.txt`
(sources best first, scored from ground-truth geometry like MVSNet: co-visible points weighted by the
triangulation angle), `rendered_depth_maps/{v:08d}.pfm` (planar z in metres, rows bottom to top, 0 = invalid).
Lists: `all_list.txt`, `train_list.txt`, `val_list.txt`, `test_list.txt` (split by scene, fixed seed).
Each scan folder holds a link `{scan} -> .`, so MVSFormer's `ROOT/{scan}/{scan}/{scan}/` nesting resolves.

IterMVS (train.py --dataset blendedmvs): export with `--size 768x576` (it resizes to exactly 768x576 without
rescaling K), then `--trainpath OUT --trainlist OUT/train_list.txt --vallist OUT/val_list.txt`.
MVSFormer (config_mvsformer_blendmvs.json): export with `--size 2048x1536` (its crops assume BlendedMVS's
2048x1536), set the data path to OUT and `train_data_list` / `val_data_list` to the list files.
`export.json` records the options used.
""", "eval": """# MVSNet evaluation export (datagen)

`mvsformer/{scan}/`: `images/{v:08d}.jpg`, `pair.txt`, `cams/{v:08d}_cam.txt` (and `depth_gt/` PFMs for
scoring; no loader reads them). There is no `cams_1/` here: MVSFormer's test loader would take it and force
a DTU depth interval. Run MVSFormer's test.py with `--testpath OUT/mvsformer --testlist
OUT/mvsformer/test_list.txt`.
`itermvs/{scan}/`: `images`, `pair.txt` and `cams_1` as relative links into `mvsformer/{scan}/` (IterMVS's
custom eval reads `cams_1/`). Run IterMVS's eval.py with `--dataset custom --testpath OUT/itermvs/{scan}`.
`export.json` records the options used.
"""}
