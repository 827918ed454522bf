"""One scene end to end: sample -> settle -> render -> ground truth -> write, with bounded retries."""
from __future__ import annotations

import logging
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .assets import Catalog
from .groundtruth import cast
from .physics import settle
from .recipe import Recipe
from .render import load, render_views
from .sample import Sample, ViewSample
from .sampling import sample_scene
from .sensor_depth import sensor_depth
from .spec import SceneSpec
from .writers.scene_dir import write_scene

log = logging.getLogger("datagen.pipeline")


@dataclass
class Timer:
    seconds: dict[str, float] = field(default_factory=dict)

    @contextmanager
    def stage(self, name: str):
        """Adds the wall time of the block to `seconds[name]`."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - t0


def render_spec(spec: SceneSpec, catalog: Catalog, timer: Timer | None = None) -> Sample:
    """Render every view of a spec. The spec goes through its JSON first, so a batch render and a rerender of
    the written scene.json start from bit-identical numbers."""
    timer = timer or Timer()
    spec = SceneSpec.from_json(spec.to_json())
    with timer.stage("scene_build"):
        loaded = load(spec, catalog)
    with timer.stage("render"):
        images = render_views(loaded)
        paired = render_views(loaded, loaded.nobarrier) if loaded.nobarrier is not None else [None] * len(images)
    views = []
    for k, (camera, rgb, rgb_nobarrier) in enumerate(zip(spec.cameras, images, paired)):
        with timer.stage("ground_truth"):
            gt = cast(loaded, camera, depth_back=spec.render.depth_back)
        sensor = None
        if spec.sensor is not None:
            with timer.stage("sensor_depth"):
                sensor = sensor_depth(spec, catalog, camera, gt.depth, k)
        views.append(ViewSample(camera, rgb, gt, sensor, rgb_nobarrier))
    return Sample(spec, tuple(views))


@dataclass
class Outcome:
    index: int
    ok: bool
    attempts: int
    seconds: dict[str, float]
    error: str | None = None
    skipped: bool = False


def generate_scene(recipe: Recipe, catalog: Catalog, seed: int, index: int, out: Path,
                   recipe_hash: str | None = None) -> Outcome:
    """Make scene `index` into `out`; each failed attempt retries with a derived sub-seed, then it is recorded."""
    timer = Timer()
    errors = []
    for attempt in range(recipe.max_attempts):
        try:
            with timer.stage("sample"):
                spec = sample_scene(recipe, catalog, seed, index, attempt, recipe_hash)
            with timer.stage("physics"):
                spec = settle(spec, recipe.physics, catalog)
            sample = render_spec(spec, catalog, timer)
            with timer.stage("write"):
                written = write_scene(out, sample)
            return Outcome(index, True, attempt + 1, timer.seconds, skipped=written is None)
        except Exception as e:  # noqa: BLE001 - a failing scene never stops the run; the log keeps why
            errors.append(f"attempt {attempt}: {type(e).__name__}: {e}")
            log.debug("scene %d attempt %d failed:\n%s", index, attempt, traceback.format_exc())
    return Outcome(index, False, recipe.max_attempts, timer.seconds, error="; ".join(errors))
