"""Load a SceneSpec into Mitsuba and path-trace RGB. The variant must be active (datagen.backend.activate)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from datagen.assets import Catalog
from datagen.render.objects import to_objects
from datagen.render.scene_dict import Label, build_scene_dict, without_barriers
from datagen.spec.models import SceneSpec


@dataclass
class LoadedScene:
    scene: object                 # mi.Scene
    labels: dict[str, Label]      # shape id -> ground-truth labels
    spec: SceneSpec
    object_scenes: dict = field(default_factory=dict)   # instance -> scene of its shapes alone (groundtruth)
    nobarrier: object | None = None   # the scene less its ignored barriers (rgb_nobarrier; what `depth` sees);
                                      # None when it has none
    bare: object | None = None        # the scene less every barrier, hard plastic too (rgb_nopackaging); None
                                      # when that is `nobarrier` or the scene itself, or the spec wants no
                                      # packaging outputs

    @property
    def truth_scene(self):
        return self.scene if self.nobarrier is None else self.nobarrier


def load(spec: SceneSpec, catalog: Catalog) -> LoadedScene:
    import mitsuba as mi

    plain, labels = build_scene_dict(spec, catalog)
    scene_dict = to_objects(plain)   # meshes made once, shared by the paired scenes
    # optimize=False: merging shapes would lose the shape -> instance map (docs/rendering.md). parallel=False:
    # objects are made in a fixed order, so they get the same Dr.Jit ids scene after scene, and the render kernel
    # holds some (the environment's, kernel_palette.py); loading in threads made 1 scene in 6 recompile
    def scene(d: dict):
        return mi.load_dict(d, optimize=False, parallel=False)

    loaded = LoadedScene(scene(scene_dict), labels, spec)
    if any(b.ignored for b in spec.barriers):
        loaded.nobarrier = scene(without_barriers(scene_dict, spec, only_ignored=True))
    if spec.render.packaging_mask and any(not b.ignored for b in spec.barriers):
        loaded.bare = scene(without_barriers(scene_dict, spec))
    return loaded


def render_rgb(loaded: LoadedScene, view_index: int, scene=None) -> np.ndarray:
    """Linear RGB radiance, H x W x 3 float32, with the spec's spp and sampler seed."""
    import mitsuba as mi

    spec = loaded.spec
    image = mi.render(loaded.scene if scene is None else scene, sensor=view_index, spp=spec.render.spp, seed=spec.render.seed)
    return np.array(image, dtype=np.float32)[..., :3]


def render_views(loaded: LoadedScene, scene=None) -> list[np.ndarray]:
    """Every view's linear RGB of `scene` (default: the full scene; pass loaded.nobarrier for the paired render):
    in one pass through the batch sensor when the scene has one (it follows the per-view sensors), else view by
    view. Same sampler seed either way."""
    import mitsuba as mi

    spec = loaded.spec
    scene = loaded.scene if scene is None else scene
    n = len(spec.cameras)
    if len(scene.sensors()) == n + 1:
        image = mi.render(scene, sensor=n, spp=spec.render.spp, seed=spec.render.seed)
        image = np.array(image, dtype=np.float32)[..., :3]
        width = spec.cameras[0].width
        return [image[:, k * width:(k + 1) * width].copy() for k in range(n)]
    return [render_rgb(loaded, k, scene) for k in range(n)]


