"""Read a dataset's scene directories back (what exporters and checkers start from)."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png


@dataclass(frozen=True)
class View:
    name: str
    K: np.ndarray               # 3x3, pixels
    world_to_camera: np.ndarray  # 4x4, OpenCV camera frame
    rgb: np.ndarray             # H x W x 3 uint8 sRGB
    depth: np.ndarray           # H x W float32, planar z, 0 = invalid
    instance: np.ndarray        # H x W uint16
    material: np.ndarray        # H x W uint8

    @property
    def size(self) -> tuple[int, int]:
        return self.rgb.shape[1], self.rgb.shape[0]


def complete_scenes(root: Path) -> list[Path]:
    """Scene directories under ROOT/scenes (or ROOT itself holding scene.json dirs) that are complete, by index.
    A scene is complete once its scene.json exists: the writer renames the whole directory into place last."""
    root = Path(root)
    base = root / schema.SCENES if (root / schema.SCENES).is_dir() else root
    return sorted(p for p in base.glob("[0-9]" * 6) if (p / schema.SCENE_JSON).is_file())


def scene_json(scene: Path) -> dict:
    return json.loads((Path(scene) / schema.SCENE_JSON).read_text())


def load_view(scene: Path, name: str) -> View:
    vdir = Path(scene) / name
    camera = json.loads((vdir / schema.CAMERA_JSON).read_text())
    return View(name=name, K=np.asarray(camera["K"], dtype=np.float64),
                world_to_camera=np.asarray(camera["world_to_camera"], dtype=np.float64),
                rgb=read_png(vdir / schema.RGB)[..., :3], depth=read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL],
                instance=read_png(vdir / schema.INSTANCE), material=read_png(vdir / schema.MATERIAL))
