"""Read a dataset's scene directories back (what exporters and checkers start from)."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from datagen.recipe.validation import first_error
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.spec.models import SceneSpec


class SceneFileError(ValueError):
    """A scene.json that cannot be read as the schema says; the message is one line naming the file and key."""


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
    """A scene's scene.json as parsed (SceneFileError if it is not a JSON object)."""
    path = Path(scene) / schema.SCENE_JSON
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:     # a copy cut short, or hand-edited
        raise SceneFileError(f"{path}: not valid JSON: {e}") from None
    if not isinstance(data, dict):
        raise SceneFileError(f"{path}: (top level): expected a JSON object, got {type(data).__name__}")
    return data


def checked_scene_json(scene: Path) -> dict:
    """scene.json checked against SceneSpec first, for readers that use its keys directly (stats, previews, point
    clouds): a missing or mistyped key is one SceneFileError naming it, not a KeyError deep inside."""
    data = scene_json(scene)
    try:
        SceneSpec.model_validate(data)
    except ValidationError as e:
        raise SceneFileError(f"{Path(scene) / schema.SCENE_JSON}: {first_error(e, SceneSpec)}") from None
    return data


def load_view(scene: Path, name: str) -> View:
    vdir = Path(scene) / name
    camera = json.loads((vdir / schema.CAMERA_JSON).read_text())
    return View(name=name, K=np.asarray(camera["K"], dtype=np.float64),
                world_to_camera=np.asarray(camera["world_to_camera"], dtype=np.float64),
                rgb=read_png(vdir / schema.RGB)[..., :3], depth=read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL],
                instance=read_png(vdir / schema.INSTANCE), material=read_png(vdir / schema.MATERIAL))
