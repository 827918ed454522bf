"""The exporters' base: the shared error (ExportError), the train/val/test split of scans (split_scans), and what
the per-view exporters (sceneflow, crestereo, bop, mono, completion) share: plan every scene first
(cheap checks of scene.json and which files exist), split the exportable scenes, then read and write one unit
(a scene, a crop or a view) at a time into a temp folder beside OUT that is fsynced and renamed into place at
the end, so OUT appears complete or not at all, also after a power loss (an earlier export there is swapped out
in one step where the filesystem can, else moved aside first and put back by the next run if the new one never
landed: datagen.durable).

A scene a format cannot use (wrong kind, a file missing or unreadable) is skipped with one warning line and
listed in the summary; it never stops the run. Errors while *writing* are not caught: they are real faults.
"""
from __future__ import annotations

import json
import logging
import shutil
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from datagen import durable
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import complete_scenes, scene_json

log = logging.getLogger("datagen.export")

# what reading a damaged or incomplete scene directory can raise (OpenEXR raises RuntimeError)
READ_ERRORS = (OSError, ValueError, KeyError, IndexError, RuntimeError)

CONVENTIONS = """Conventions (datagen, docs/scene-format.md): metres unless a file says otherwise, float32 arrays;
camera frame OpenCV (x right, y down, z forward); K in pixels with pixel (0,0)'s centre at (0,0);
world_to_camera is a rigid 4x4. Depth is planar z (not ray length), 0 = no hit / invalid. Ground truth
ignores soft barriers (elastic bands, soft plastic film: `depth` is the surface behind them) and keeps hard
plastic. Source files are the dataset's `scenes/{index:06d}/{view}/...` (see its README).
"""


class ExportError(ValueError):
    """Input that cannot be exported (named with the scene and what is wrong)."""


def split_scans(scans: list[str], fractions: tuple[float, float, float], seed: int) -> dict[str, list[str]]:
    """train / val / test by scene: a fixed-seed shuffle cut at the fractions; each list sorted."""
    if any(f < 0 for f in fractions) or not 0.999 < sum(fractions) < 1.001:
        raise ExportError(f"split fractions must be >= 0 and sum to 1, got {list(fractions)}")
    order = [scans[i] for i in np.random.default_rng(seed).permutation(len(scans))]
    n_val = round(fractions[1] * len(order))
    if fractions[1] > 0 and len(order) >= 2:
        n_val = max(n_val, 1)            # a small export still gets a validation scene
    n_train = min(round(fractions[0] * len(order)), len(order) - n_val)
    return {"train": sorted(order[:n_train]), "val": sorted(order[n_train:n_train + n_val]),
            "test": sorted(order[n_train + n_val:])}


class Skip(Exception):
    """This scene (or crop, or view) cannot be exported in this format; the message says why."""


@dataclass(frozen=True)
class Unit:
    """One thing an exporter writes: a scene, one of its crops or one of its views."""
    name: str          # output stem, e.g. 000003, 000003_c002, 000003_left
    scene: Path        # the scene directory
    folder: Path       # the directory holding the view folders (the scene, or crops/cNNN)
    views: tuple[str, ...]
    spec: dict         # scene.json


@dataclass
class ExportSummary:
    exported: list[str]                       # unit names written
    skipped: list[str]                        # "name: reason", one per skipped scene or unit
    splits: dict[str, list[str]]              # split folder -> scene names
    counts: dict[str, int] = field(default_factory=dict)   # format-specific tallies (e.g. dropped pixels)


def require(folder: Path, names: list[str], scene: Path) -> None:
    """Skip unless every file exists (named relative to the scene in the message)."""
    missing = [str((folder / n).relative_to(scene)) for n in names if not (folder / n).is_file()]
    if missing:
        raise Skip(f"missing {', '.join(missing)}")


def stereo_pair(spec: dict) -> tuple[str, str]:
    """(left, right) view names of a stereo scene, or Skip for single- and multi-view scenes."""
    for cam in spec.get("cameras", []):
        if cam.get("stereo_pair"):
            return tuple(cam["stereo_pair"])
    raise Skip(f"not a stereo scene (views {', '.join(spec.get('views', []))})")


def barrier_free_rgb(folder: Path, spec: dict) -> str:
    """The file name of the barrier-free image: rgb_nobarrier.png in scenes with barriers, else rgb.png (a scene
    without barriers is its own barrier-free render)."""
    return schema.RGB_NOBARRIER if spec.get("barriers") or (folder / schema.RGB_NOBARRIER).is_file() else schema.RGB


def stereo_plan(crops: bool, needed: Callable[[Path, dict], list[str]]):
    """A plan giving one unit per scene (or per shelf crop) of a stereo pair, after checking that each view
    folder holds the files `needed(view_folder, spec)` names."""
    def plan(scene: Path, spec: dict) -> list[Unit]:
        views = stereo_pair(spec)
        units = []
        for folder in (crop_folders(scene) if crops else [scene]):
            for v in views:
                require(folder / v, needed(folder / v, spec), scene)
            name = scene.name if folder == scene else f"{scene.name}_{folder.name}"
            units.append(Unit(name, scene, folder, views, spec))
        return units
    return plan


def crop_folders(scene: Path) -> list[Path]:
    folders = sorted(p for p in (scene / schema.CROPS).glob("c[0-9][0-9][0-9]") if (p / schema.CROP_JSON).is_file())
    if not folders:
        raise Skip("has no crops")
    return folders


def view_units(scene: Path, spec: dict, needed: list[str]) -> list[Unit]:
    """One unit per view (named {scene}_{view}), after checking each view folder holds the needed files."""
    views = spec.get("views") or []
    if not views:
        raise Skip("scene.json lists no views")
    for v in views:
        require(scene / v, needed, scene)
    return [Unit(f"{scene.name}_{v}", scene, scene, (v,), spec) for v in views]


def read_rgb(path: Path) -> np.ndarray:
    rgb = read_png(path)
    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] < 3:
        raise Skip(f"{path.name} is not 8-bit RGB ({rgb.dtype}, shape {rgb.shape})")
    return np.ascontiguousarray(rgb[..., :3])


def read_channel(path: Path, channel: str) -> np.ndarray:
    return np.asarray(read_exr(path)[channel], dtype=np.float32)


def camera(folder: Path) -> dict:
    return json.loads((folder / schema.CAMERA_JSON).read_text())


@contextmanager
def staged(out: Path) -> Iterator[Path]:
    """A temp folder beside OUT, renamed to OUT when the block ends without error (an earlier datagen export at
    OUT is replaced; any other non-empty OUT is refused before work starts)."""
    out = Path(out).absolute()
    durable.recover(out.parent, out.name)   # what a killed export into OUT left: its temp, or OUT moved aside
    if out.exists() and (not out.is_dir() or (any(out.iterdir()) and not (out / "export.json").is_file())):
        raise ExportError(f"{out} exists and is not an earlier datagen export; choose a new or empty folder")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = durable.temp_path(out)
    with durable.claimed_dir(tmp):   # locked: a concurrent export's recover leaves it alone
        try:
            yield tmp
            durable.replace_dir(tmp, out)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise


def run_export(root: Path, out: Path, fmt: str, *, plan: Callable[[Path, dict], list[Unit]],
               load: Callable[[Unit], object], write: Callable[[Path, str, int, Unit, object, dict], None],
               split: tuple[float, float, float], split_seed: int, split_names: dict[str, str],
               readme: str, options: dict, progress=None, finish: Callable[[Path, dict], None] | None = None
               ) -> ExportSummary:
    """The shared driver. plan(scene, spec) -> units or Skip; load(unit) -> data (may raise Skip or a read
    error); write(tmp_out, split_folder, position_in_split, unit, data, counts). Splits are by scene (a scene's
    crops and views stay together); split_names maps split_scans' train/val/test to folder names."""
    scenes = complete_scenes(root)
    if not scenes:
        raise ExportError(f"{root}: no complete scene directories (scenes/NNNNNN/scene.json)")
    planned: dict[str, list[Unit]] = {}
    skipped: list[str] = []

    def skip(name: str, reason) -> None:
        skipped.append(f"{name}: {reason}")
        log.warning("%s export: skipped %s: %s", fmt, name, reason)

    for scene in scenes:
        try:
            units = plan(scene, scene_json(scene))
        except (Skip, *READ_ERRORS) as e:
            skipped.append(f"{scene.name}: {e}")     # logged below, unless the error names them all anyway
            continue
        planned[scene.name] = units
    if not planned:
        raise ExportError(f"{root}: no scene can be exported as {fmt}: " + "; ".join(skipped))
    for line in skipped:
        log.warning("%s export: skipped %s", fmt, line)
    splits: dict[str, list[str]] = {}
    for s, names in split_scans(sorted(planned), split, split_seed).items():
        splits[split_names[s]] = sorted(splits.get(split_names[s], []) + names)
    summary = ExportSummary([], skipped, splits)
    order = [(folder, name) for folder, names in splits.items() for name in names]
    with staged(out) as tmp:
        position: dict[str, int] = {}
        for folder, name in (progress(order) if progress else order):
            for unit in planned[name]:
                try:
                    data = load(unit)
                except (Skip, *READ_ERRORS) as e:
                    skip(unit.name, e)
                    continue
                write(tmp, folder, position.setdefault(folder, 0), unit, data, summary.counts)
                position[folder] += 1
                summary.exported.append(unit.name)
        if not summary.exported:
            raise ExportError(f"{root}: nothing could be exported as {fmt}: " + "; ".join(skipped))
        if finish is not None:
            finish(tmp, summary.counts)
        (tmp / "README.md").write_text(readme + "\n" + CONVENTIONS)
        (tmp / "export.json").write_text(json.dumps(
            {"format": fmt, **options, "split": list(split), "split_seed": split_seed, "splits": splits,
             "exported": summary.exported, "skipped": skipped, "counts": summary.counts}, indent=1) + "\n")
    return summary
