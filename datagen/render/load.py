"""Load a SceneSpec into Mitsuba and path-trace RGB. The variant must be active (datagen.backend.activate)."""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from datagen.assets import Catalog
from datagen.render.adaptive import render_adaptive
from datagen.render.barrier_samples import render_with_barrier_samples
from datagen.render.light_selection import select_visible_lights
from datagen.render.loop import render_film
from datagen.render.objects import to_objects
from datagen.render.scene_dict import Label, build_scene_dict, without_barriers
from datagen.render.wavelengths import WavelengthDensity, film_density, lamp_density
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
    select_lights(spec, [s for s in (loaded.scene, loaded.nobarrier, loaded.bare) if s is not None],
                  loaded.truth_scene)
    return loaded


def select_lights(spec: SceneSpec, scenes: list, truth_scene) -> None:
    """render.light_selection: visible sets every scene's emitter weights from `truth_scene` seen through the
    spec's views (render/light_selection.py); a scalar variant keeps Mitsuba's uniform choice and says so."""
    import mitsuba as mi

    if spec.render.light_selection != "visible":
        return
    if mi.variant().startswith("scalar"):
        warnings.warn(f"render.light_selection: visible needs a JIT variant: {mi.variant()} picks lights uniformly",
                      stacklevel=2)
        return
    select_visible_lights(scenes, truth_scene, truth_scene.sensors()[:len(spec.cameras)], spec.render.seed)


def render_rgb(loaded: LoadedScene, view_index: int, scene=None) -> np.ndarray:
    """Linear RGB radiance, H x W x 3 float32, with the spec's spp and sampler seed."""
    return _render_sensor(loaded.spec, loaded.scene if scene is None else scene, view_index)[0]


@dataclass(frozen=True)
class RenderedViews:
    images: list[np.ndarray]              # per view, H x W x 3 float32 linear radiance
    spp: list[np.ndarray] | None = None   # per view, H x W samples per pixel (adaptive sampling, barrier samples)


def render_views(loaded: LoadedScene, scene=None, barrier_pixels: list[np.ndarray] | None = None) -> RenderedViews:
    """Every view's linear RGB of `scene` (default: the full scene; pass loaded.nobarrier for the paired render):
    in one pass through the batch sensor when the scene has one (it follows the per-view sensors), else view by
    view. Same sampler seed either way; adaptively sampled when the spec sets render.target_error; with
    render.barrier_spp_factor, that many times the samples in each view's `barrier_pixels` (H x W bool)."""
    spec = loaded.spec
    scene = loaded.scene if scene is None else scene
    n = len(spec.cameras)
    if len(scene.sensors()) == n + 1:
        pixels = None if barrier_pixels is None else np.concatenate(barrier_pixels, axis=1)
        image, spp = _render_sensor(spec, scene, n, pixels)
        width = spec.cameras[0].width
        columns = [slice(k * width, (k + 1) * width) for k in range(n)]
        views = [image[:, c].copy() for c in columns]
        return RenderedViews(views, None if spp is None else [spp[:, c] for c in columns])
    rendered = [_render_sensor(spec, scene, k, None if barrier_pixels is None else barrier_pixels[k])
                for k in range(n)]
    spp = None if any(s is None for _, s in rendered) else [s for _, s in rendered]
    return RenderedViews([image for image, _ in rendered], spp)


def _render_sensor(spec: SceneSpec, scene, sensor_index: int,
                   barrier_pixels: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """(linear RGB, samples per pixel or None) of one sensor's film: datagen's render loop (render/loop.py) for
    box-filtered (denoised), adaptive and barrier-sampled images, where a JIT variant runs; Mitsuba's otherwise
    (a scalar variant then takes spp everywhere: the spp map is left out, as for any uniform image)."""
    import mitsuba as mi

    render = spec.render
    sensor = scene.sensors()[sensor_index]
    wavelengths = wavelength_density(spec, sensor)
    jit = not mi.variant().startswith("scalar")
    if barrier_pixels is not None:      # given only when render.barrier_spp_factor > 1 (pipeline.py)
        if jit:
            return render_with_barrier_samples(scene, sensor, render.spp, render.barrier_spp_factor,
                                               barrier_pixels, render.seed, wavelengths)
        warnings.warn(f"render.barrier_spp_factor needs a JIT variant: {mi.variant()} takes spp everywhere",
                      stacklevel=2)
    if render.target_error is not None:
        done = render_adaptive(scene, sensor, render.spp, render.target_error, render.max_spp, render.seed,
                               wavelengths=wavelengths)
        return done.rgb, done.spp
    # a barrier-sampled scene whose views show no band (no pixels given) stays in datagen's loop too: layouts/
    # scene.py chose its wavelengths (the lamps') for that loop, and Mitsuba's cannot draw them
    if jit and (render.denoise == "oidn" or render.barrier_spp_factor > 1):
        return render_film(scene, sensor, render.spp, render.seed, wavelengths), None
    image = mi.render(scene, sensor=sensor_index, spp=render.spp, seed=render.seed)
    return np.array(image, dtype=np.float32)[..., :3], None


def wavelength_density(spec: SceneSpec, sensor) -> WavelengthDensity | None:
    """The lamps' wavelength density (render/wavelengths.py) when the spec asks for it and this variant and film
    can draw from it (a spectral JIT variant, hdrfilm); None: the film's own density."""
    import mitsuba as mi

    if spec.render.wavelengths != "lamps" or not mi.variant().endswith("spectral") \
            or mi.variant().startswith("scalar") or mi.has_flag(sensor.film().flags(), mi.FilmFlags.Special):
        return None
    return lamp_density(spec.lights, film_density())
