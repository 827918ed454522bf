"""One scene end to end: sample -> settle -> render -> ground truth -> write, with bounded retries."""
from __future__ import annotations

import logging
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from datagen.assets import Catalog
from datagen.geometry.objects import primitive_geometry
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import settle
from datagen.recipe.models import Recipe
from datagen.recipe.resources import ResourceError
from datagen.render import camera_noise, kernel_palette
from datagen.render.barrier_samples import barrier_pixels
from datagen.render.denoise import denoise_views
from datagen.render.exposure import metered_spec, needs_metering, sensor_white
from datagen.render.groundtruth import cast
from datagen.render.load import load, render_views
from datagen.render.sensor_depth import sensor_depth
from datagen.scene_dir.writer import write_scene
from datagen.spec.models import SceneSpec
from datagen.spec.sample import Sample, ViewSample

log = logging.getLogger("datagen.pipeline")


@dataclass
class Timer:
    seconds: dict[str, float] = field(default_factory=dict)
    clock: Callable[[], float] = field(default=time.perf_counter, repr=False)   # wall time; estimate adds CPU time
    _nested: list[float] = field(default_factory=list, repr=False)   # per open stage: seconds of stages inside it

    @contextmanager
    def stage(self, name: str):
        """Adds the time of the block (by `clock`) to `seconds[name]`. A stage opened inside another (asset_load
        during sample) is taken out of the outer one, so no second is counted twice and the shares of stages add
        up."""
        t0 = self.clock()
        self._nested.append(0.0)
        try:
            yield
        finally:
            elapsed = self.clock() - t0
            self.seconds[name] = self.seconds.get(name, 0.0) + elapsed - self._nested.pop()
            if self._nested:
                self._nested[-1] += elapsed

    def timing_assets(self, catalog: Catalog) -> "_AssetTiming":
        """`catalog` with the time spent reading stored assets counted as the stage `asset_load`."""
        return _AssetTiming(catalog, self)


class _AssetTiming:
    """A catalog stand-in: everything is the catalog's, except that `stored` runs as the timer's `asset_load`
    stage. Assets are read wherever a stage first needs them, so this is the only cheap way to time the reads."""

    def __init__(self, catalog: Catalog, timer: Timer):
        self._catalog, self._timer = catalog, timer

    def __getattr__(self, name):
        return getattr(self._catalog, name)

    def stored(self, asset_id: str):
        with self._timer.stage("asset_load"):
            return self._catalog.stored(asset_id)


def render_spec(spec: SceneSpec, catalog: Catalog, timer: Timer | None = None) -> Sample:
    """Render every view of a spec. The spec goes through its JSON first, so a batch render and a rerender of
    the written scene.json start from bit-identical numbers."""
    timer = timer or Timer()
    spec = SceneSpec.from_json(spec.to_json())
    with timer.stage("scene_build"):
        loaded = load(spec, catalog)
    with timer.stage("ground_truth"):    # before the colour: render.barrier_spp_factor samples where it shows bands
        truths = [cast(loaded, camera, depth_back=spec.render.depth_back) for camera in spec.cameras]
    with timer.stage("render"):
        extra = _barrier_pixels(spec, truths)
        rendered = render_views(loaded, barrier_pixels=extra)
        images = rendered.images
        spp = rendered.spp or [None] * len(images)
        # the paired renders take rgb's pixels and counts: outside the bands a pair must agree (datagen verify);
        # at spp alone there, a 160x128 4 spp pair differed by 2.3 levels (median) outside them
        # (docs/rendering.md, Samples behind the bands). No ignored barrier (no hard plastic) in this scene: the
        # paired render is the one already made
        if loaded.nobarrier is not None:
            paired = render_views(loaded, loaded.nobarrier, extra).images
        else:
            paired = [rgb.copy() if spec.render.paired or spec.barriers else None for rgb in images]
        if loaded.bare is not None:
            bare = render_views(loaded, loaded.bare, extra).images
        else:
            bare = [p.copy() if spec.render.packaging_mask else None for p in paired]
    noisy = [{} for _ in spec.cameras]
    if spec.render.denoise == "oidn":
        with timer.stage("denoise"):
            images, paired, bare = _denoised(spec, loaded, images, paired, bare, noisy)
    if needs_metering(spec):    # after denoising, before the camera's noise (render/exposure.py says why)
        spec = metered_spec(spec, images, [gt.depth > 0 for gt in truths], paired, bare)
    if spec.camera_noise is not None:
        with timer.stage("camera_noise"):
            images, paired, bare = (_camera_views(spec, views) for views in (images, paired, bare))
    views = []
    for k, (camera, rgb, rgb_nobarrier, rgb_bare, spp_map, gt) in enumerate(
            zip(spec.cameras, images, paired, bare, spp, truths)):
        sensor = None
        if spec.sensor is not None:
            with timer.stage("sensor_depth"):
                sensor = sensor_depth(spec, catalog, camera, gt.depth, k)
        views.append(ViewSample(camera, rgb, gt, sensor, rgb_nobarrier, rgb_bare, noisy[k], spp_map))
    return Sample(spec, tuple(views))


def _barrier_pixels(spec: SceneSpec, truths) -> list | None:
    """Per view, the pixels render.barrier_spp_factor gives more samples (where a band is the first surface, and
    a border); None when the factor is 1 or the scene shows no band."""
    masks = [gt.barrier_mask for gt in truths]
    if spec.render.barrier_spp_factor <= 1 or all(m is None or not m.any() for m in masks):
        return None
    return [np.zeros((c.height, c.width), bool) if m is None else barrier_pixels(m)
            for c, m in zip(spec.cameras, masks)]


def _camera_views(spec: SceneSpec, views: list):
    """Each view's image as the camera records it (None stays None); every image of view k draws the same
    noise, seed + k, so pairs with and without barriers stay paired."""
    noise = spec.camera_noise
    return [None if rgb is None else camera_noise.apply(rgb, spec.render.exposure, camera, noise, noise.seed + k,
                                                   sensor_white(spec.render))
            for k, (camera, rgb) in enumerate(zip(spec.cameras, views))]


def _denoised(spec: SceneSpec, loaded, images, paired, bare, noisy: list[dict]):
    """The three colour passes denoised, each with the guides of the scene it rendered (a copied pass, made
    when the scene has no such barrier, is a copy of the denoised one); the raw images go into `noisy`."""
    passes = {"rgb": (images, loaded.scene), "rgb_nobarrier": (paired, loaded.nobarrier),
              "rgb_nopackaging": (bare, loaded.bare)}
    done = {}
    for name, (views, scene) in passes.items():
        if views[0] is None:
            done[name] = views
            continue
        if scene is None:      # the pass copies another: rgb_nobarrier of rgb, rgb_nopackaging of rgb_nobarrier
            source = done["rgb" if name == "rgb_nobarrier" else "rgb_nobarrier"]
            done[name] = [v.copy() for v in source]
        else:
            done[name] = denoise_views(spec, scene, views)
        if spec.render.keep_noisy:
            for k, raw in enumerate(views):
                noisy[k][name] = raw
    return done["rgb"], done["rgb_nobarrier"], done["rgb_nopackaging"]


@dataclass
class Outcome:
    index: int
    ok: bool
    attempts: int
    seconds: dict[str, float]
    error: str | None = None
    skipped: bool = False             # ok, but another worker had already written the scene
    host: str | None = None           # host name of the machine that ran it (set by the executor)
    worker: int | None = None         # pid of the process that ran it (set by the executor)
    peak_rss_mb: float | None = None  # that process's peak resident memory so far (set by the executor)
    spp_mean: float | None = None     # mean samples per pixel of the views' rgb (adaptive sampling varies it)

    @property
    def status(self) -> str:
        """ok / failed / skipped, as the run log and `datagen report` name it."""
        return "failed" if not self.ok else "skipped" if self.skipped else "ok"


def spp_mean(sample: Sample) -> float:
    """Mean samples per pixel of the views' rgb: the spec's spp, or the adaptive maps' mean."""
    maps = [v.spp for v in sample.views if v.spp is not None]
    if not maps:
        return float(sample.spec.render.spp)
    return float(np.mean([m.mean() for m in maps]))


def generate_scene(recipe: Recipe, catalog: Catalog, seed: int, index: int, out: Path,
                   recipe_hash: str | None = None, timer: Timer | None = None) -> Outcome:
    """Make scene `index` into `out`; each failed attempt retries with a derived sub-seed, then it is recorded.
    `timer` (default: a new Timer) collects the seconds per stage (`datagen estimate` passes one that also
    separates kernel compile time)."""
    timer = Timer() if timer is None else timer
    catalog = timer.timing_assets(catalog)
    errors = []
    for attempt in range(recipe.max_attempts):
        # primitive_geometry's cache serves the lookups of one scene; sizes are drawn per attempt, so older entries
        # are never asked for again and would only hold memory (+0.2 MB a scene in a worker, up to 256 entries)
        primitive_geometry.cache_clear()
        try:
            with timer.stage("sample"):
                spec = sample_scene(recipe, catalog, seed, index, attempt, recipe_hash)
            with timer.stage("physics"):
                spec = settle(spec, recipe.physics, catalog)
            with timer.stage("scene_build"):   # once per worker: every scene of the recipe then shares a kernel
                kernel_palette.hold(recipe, catalog)
            sample = render_spec(spec, catalog, timer)
            with timer.stage("write"):
                written = write_scene(out, sample)
            return Outcome(index, True, attempt + 1, timer.seconds, skipped=written is None,
                           spp_mean=spp_mean(sample))
        except ResourceError as e:   # a missing file stays missing: another draw cannot help
            errors.append(f"attempt {attempt}: {type(e).__name__}: {e}")
            return Outcome(index, False, attempt + 1, timer.seconds, error="; ".join(errors))
        except Exception as e:  # noqa: BLE001 - a failing scene never stops the run; the log keeps why
            errors.append(f"attempt {attempt}: {type(e).__name__}: {e}")
            log.debug("scene %d attempt %d failed:\n%s", index, attempt, traceback.format_exc())
    return Outcome(index, False, recipe.max_attempts, timer.seconds, error="; ".join(errors))
