"""Render the estimate's scenes, all in one spawned worker process (a fresh one, as a run starts its workers) into
a temp folder that is removed afterwards: scene 0 as the worker's first scene (its start-up falls in it), then
scenes 0..k-1 at the estimate's size (scene 0 once more, so that the start-up is the difference of one scene
rendered twice, not of two scenes), then the last of them twice at the calibration size (the first time
compiles that size's kernels)."""
from __future__ import annotations

import multiprocessing
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Callable

from datagen.estimate import worker
from datagen.estimate.measurement import Measurement, SceneTiming, Size, calibration_size
from datagen.recipe.models import Recipe
from datagen.run.config import RunConfig
from datagen.run.local import usable_cores


def _one_core() -> int | None:
    """The core the measuring worker is pinned to (None where the OS cannot pin)."""
    try:
        return max(os.sched_getaffinity(0))
    except AttributeError:
        return None


def measure(recipe: Recipe, full: Size, count: int, seed: int, library: Path | None, variant: str, gpu: bool,
            say: Callable[[str], None] = lambda line: None) -> Measurement:
    """`recipe` is the recipe at the estimate's size (overrides applied), `full` the recipe's own size. On a CPU
    variant the worker renders with one thread on one core (the rate of one worker of a run with a worker per
    core), and its CPU seconds are counted; on a GPU with the machine's cores, as `render` runs its one GPU
    worker, and wall seconds are counted (CPU time would miss the GPU's)."""
    measured = Size.of(recipe)
    calibration = calibration_size(measured, full)
    core = None if gpu else _one_core()
    threads = usable_cores() if gpu else 1
    recipes = {"warmup": recipe, "measured": recipe}
    order = [("warmup", 0)] + [("measured", index) for index in range(count)]
    if calibration is not None:   # the last measured scene again: the same scene at two sizes
        recipes["calibration-first"] = recipes["calibration"] = recipe.with_overrides(**calibration.overrides())
        # twice: the first compiles the size's kernels (they hold the size), which would swamp the second
        order += [("calibration-first", count - 1), ("calibration", count - 1)]
    timings: list[SceneTiming] = []
    with tempfile.TemporaryDirectory(prefix="datagen-estimate-") as tmp:
        configs = {name: RunConfig(r, seed, Path(tmp) / name, r.digest(), library) for name, r in recipes.items()}
        started = time.perf_counter()
        with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"), initializer=worker.start,
                                 initargs=(variant, threads, core, library, os.getpid())) as pool:
            for name, index in order:
                done = pool.submit(worker.measure_scene, configs[name], index).result()
                timings.append(done)
                if len(timings) == 1:
                    first_wall = time.perf_counter() - started   # the process's start and set-up included
                say(f"estimate: scene {index} at {done.size.label()} took {sum(done.seconds.values()):.1f} s "
                    f"({len(timings)}/{len(order)})")
    again = timings[-1] if calibration is not None else None
    return Measurement(timings[0], tuple(timings[1:count + 1]), first_wall, again, variant, threads,
                       core is not None, "wall" if gpu else "cpu")
