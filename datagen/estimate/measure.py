"""Render the estimate's scenes, all in one spawned worker process (a fresh one, as a run starts its workers) into
a temp folder that is removed afterwards: scene 0 as the worker's first scene (its start-up falls in it), then
scenes 0..k-1 at the estimate's size (scene 0 once more, so that the start-up is the difference of one scene
rendered twice, not of two scenes), then the one closest to their mean at each calibration step's size (twice
where the first time compiled that size's kernels: size and spp are constants of a kernel)."""
from __future__ import annotations

import multiprocessing
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Callable

from datagen.estimate import worker
from datagen.estimate.measurement import Measurement, SceneTiming, Size, calibration_steps
from datagen.recipe.models import Recipe
from datagen.run.config import RunConfig
from datagen.run.local import usable_cores


def _one_core() -> int | None:
    """The core the measuring worker is pinned to (None where the OS cannot pin)."""
    try:
        return max(os.sched_getaffinity(0))
    except AttributeError:
        return None


def _compiled(scene: SceneTiming) -> bool:
    """Kernel making was more than 2 % of the scene (loads from Dr.Jit's disk cache are far less)."""
    return scene.compile_total("wall") > 0.02 * sum(scene.seconds.values())


def _closest_to_mean(scenes: list[SceneTiming], clock: str) -> int:
    """The index of the scene whose steady seconds lie closest to the mean: its shares of time that grow are
    applied to the mean (a tabletop scene of one bare item grows less than one of three packed items)."""
    seconds = {s.index: sum(s.steady(clock).values()) for s in scenes}
    mean = sum(seconds.values()) / len(seconds)
    return min(seconds, key=lambda index: abs(seconds[index] - mean))


def measure(recipe: Recipe, full: Size, count: int, seed: int, library: Path | None, variant: str, gpu: bool,
            say: Callable[[str], None] = lambda line: None) -> Measurement:
    """`recipe` is the recipe at the estimate's size (overrides applied), `full` the recipe's own size. On a CPU
    variant the worker renders with one thread on one core (the rate of one worker of a run with a worker per
    core), and its CPU seconds are counted; on a GPU with the machine's cores, as `render` runs its one GPU
    worker, and wall seconds are counted (CPU time would miss the GPU's)."""
    steps = calibration_steps(Size.of(recipe), full)
    core = None if gpu else _one_core()
    threads = usable_cores() if gpu else 1
    recipes = {"warmup": recipe, "measured": recipe,
               **{name: recipe.with_overrides(**size.overrides()) for name, size in steps.items()}}
    done: dict[str, list[SceneTiming]] = {name: [] for name in recipes}
    with tempfile.TemporaryDirectory(prefix="datagen-estimate-") as tmp:
        configs = {name: RunConfig(r, seed, Path(tmp) / name, r.digest(), library) for name, r in recipes.items()}
        started = time.perf_counter()
        with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"), initializer=worker.start,
                                 initargs=(variant, threads, core, library, os.getpid())) as pool:

            def scene(name: str, index: int, again: bool = False) -> SceneTiming:
                out = configs[name] if not again else replace(configs[name], out=Path(tmp) / f"{name}-again")
                timing = pool.submit(worker.measure_scene, out, index).result()
                done[name].append(timing)
                say(f"estimate: scene {index} at {timing.size.label()} took {sum(timing.seconds.values()):.1f} s"
                    + (" (kernels compiled)" if _compiled(timing) else ""))
                return timing

            scene("warmup", 0)
            first_wall = time.perf_counter() - started   # the process's start and set-up included
            for index in range(count):
                scene("measured", index)
            typical = _closest_to_mean(done["measured"], "wall" if gpu else "cpu")
            for name in steps:   # the same scene at three sizes
                if _compiled(scene(name, typical)):
                    done[name].pop()
                    scene(name, typical, again=True)
    return Measurement(done["warmup"][0], tuple(done["measured"]), first_wall,
                       {name: done[name][0] for name in steps}, variant, threads, core is not None,
                       "wall" if gpu else "cpu")
