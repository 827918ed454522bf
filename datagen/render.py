"""Load a SceneSpec into Mitsuba and path-trace RGB. The variant must be active (datagen.backend.activate)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .assets import Catalog
from .mitsuba_scene import Label, build_scene_dict
from .spec import SceneSpec


@dataclass
class LoadedScene:
    scene: object                 # mi.Scene
    labels: dict[str, Label]      # shape id -> ground-truth labels
    spec: SceneSpec
    object_scenes: dict = field(default_factory=dict)   # instance -> scene of its shapes alone (groundtruth)


def load(spec: SceneSpec, catalog: Catalog) -> LoadedScene:
    import mitsuba as mi

    scene_dict, labels = build_scene_dict(spec, catalog)
    # optimize=False: merging shapes would lose the shape -> instance map (DESIGN.md)
    return LoadedScene(mi.load_dict(scene_dict, optimize=False), labels, spec)


def render_rgb(loaded: LoadedScene, view_index: int) -> np.ndarray:
    """Linear RGB radiance, H x W x 3 float32, with the spec's spp and sampler seed."""
    import mitsuba as mi

    spec = loaded.spec
    image = mi.render(loaded.scene, sensor=view_index, spp=spec.render.spp, seed=spec.render.seed)
    return np.array(image, dtype=np.float32)[..., :3]


def render_views(loaded: LoadedScene) -> list[np.ndarray]:
    """Every view's linear RGB: in one pass through the batch sensor when the scene has one (it follows the
    per-view sensors), else view by view."""
    import mitsuba as mi

    spec = loaded.spec
    n = len(spec.cameras)
    sensors = loaded.scene.sensors()
    if len(sensors) == n + 1:
        image = mi.render(loaded.scene, sensor=n, spp=spec.render.spp, seed=spec.render.seed)
        image = np.array(image, dtype=np.float32)[..., :3]
        width = spec.cameras[0].width
        return [image[:, k * width:(k + 1) * width].copy() for k in range(n)]
    return [render_rgb(loaded, k) for k in range(n)]


def to_srgb8(linear: np.ndarray, exposure: float) -> np.ndarray:
    """PNG pixels = sRGB(clip(exposure * linear)), 8-bit."""
    x = np.clip(np.nan_to_num(linear * exposure, nan=0.0, posinf=1.0), 0.0, 1.0)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)
