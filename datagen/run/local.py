"""Run many scenes: skip complete ones (resume), retry inside each scene, log every outcome, show progress.

Scenes run in this process (one worker) or in a pool of spawned worker processes, each replaced after a bounded
number of scenes (long-lived renderer processes grow). Scene i depends only on the dataset seed and i, so the
worker count, the shard and the order in which scenes finish never change a byte of the output.
"""
from __future__ import annotations

import json
import logging
import multiprocessing
import os
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Callable, Iterable, Iterator

from tqdm import tqdm

from datagen.assets import Catalog
from datagen.layouts.scene import dataset_classes
from datagen.recipe.models import Recipe
from datagen.render.backend import choose
from datagen.run.config import RunConfig
from datagen.run.pipeline import Outcome
from datagen.run.ray_executor import RayOptions, in_ray
from datagen.run.runlog import RunLog
from datagen.run.worker import make_scene, start_worker, with_process, worker_scene
from datagen.scene_dir import destination
from datagen.scene_dir.destination import is_url
from datagen.scene_dir.writer import is_complete, remove_stale_temps, write_classes

log = logging.getLogger("datagen.executors")


class DatasetMismatch(ValueError):
    """OUT already holds scenes of another recipe or seed: resuming into it would mix two datasets."""


def usable_cores() -> int:
    """Cores this process may run on (a container or `taskset` can allow fewer than the machine has)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:   # not on Linux
        return os.cpu_count() or 1


def default_workers(variant: str) -> int:
    """One process per core on the CPU backends; one on a GPU (several processes would share one device)."""
    return 1 if variant.startswith("cuda") else usable_cores()


def parse_shard(text: str) -> tuple[int, int]:
    """'k/K' -> (k, K) with 0 <= k < K; ValueError says what was expected."""
    try:
        k, total = (int(v) for v in text.split("/"))
    except ValueError:
        raise ValueError(f"expected k/K such as 0/4, got {text!r}") from None
    if total < 1 or not 0 <= k < total:
        raise ValueError(f"expected k/K with 0 <= k < K, got {text!r}")
    return k, total


def shard_indices(scenes: int, shard: tuple[int, int] | None) -> list[int]:
    """Scene indices 0..scenes-1 that shard (k, K) owns: i % K == k. The K shards together hold each index once."""
    k, total = shard or (0, 1)
    return list(range(k, scenes, total))


def _first_scene(out) -> tuple[str, dict] | None:
    """(where, content) of the lowest complete scene's scene.json in OUT (a path or a URL), or None."""
    if is_url(out):
        return destination.first_scene_json(out)
    for path in sorted((Path(out) / "scenes").glob("[0-9]" * 6 + "/scene.json"))[:1]:
        return str(path), json.loads(path.read_text())
    return None


def check_same_dataset(out, recipe_hash: str, seed: int) -> None:
    """Resume only into a directory made by the same recipe (after overrides) and seed."""
    first = _first_scene(out)
    if first is not None:
        where, spec = first
        if spec.get("recipe_hash") != recipe_hash or spec.get("dataset_seed") != seed:
            raise DatasetMismatch(
                f"{out} holds scenes of another recipe or seed ({where}: recipe_hash {spec.get('recipe_hash', '?')[:12]}, "
                f"seed {spec.get('dataset_seed')}; this run: {recipe_hash[:12]}, seed {seed}); use another --out")


def _in_process(run: RunConfig, catalog: Catalog, todo: list[int]) -> Iterator[Outcome]:
    """One scene after another in this process (the backend must already be active here)."""
    for index in todo:
        yield with_process(make_scene(run, catalog, index))


def _drain(pool: ProcessPoolExecutor, queue: deque, in_flight: int, task: tuple) -> Iterator[Outcome]:
    """Run `queue`'s scenes on `pool`, `in_flight` at a time, yielding outcomes as scenes finish.

    A new scene is submitted only when one finishes, never a backlog: CPython 3.11-3.14's pool with
    max_tasks_per_child stops replacing workers that exited while tasks wait in its queue, and hangs (gh-115634).
    Ctrl-C empties the queue, lets the scenes in flight finish, then raises KeyboardInterrupt.
    A worker that dies (killed, out of memory, crashed) breaks the pool: the scenes then running are recorded as
    failed, and the caller starts a new pool for the rest."""
    running = {}

    def submit() -> None:
        index = queue.popleft()
        running[pool.submit(*task, index)] = index

    while queue and len(running) < in_flight:
        submit()
    broken = interrupted = False
    while running:
        try:
            done, _ = wait(running, return_when=FIRST_COMPLETED)
        except KeyboardInterrupt:
            if interrupted:
                raise
            log.warning("interrupted: finishing the %d scene(s) in flight, then stopping", len(running))
            interrupted = True
            queue.clear()
            continue
        for future in done:
            index = running.pop(future)
            try:
                yield future.result()
            except BrokenProcessPool as e:
                broken = True
                yield Outcome(index, False, 0, {}, error=f"worker process died while this scene ran: {e}")
            except Exception as e:  # noqa: BLE001 - e.g. the catalog failed to load in the worker: record, go on
                yield Outcome(index, False, 0, {}, error=f"{type(e).__name__}: {e}")
            if queue and not broken:
                submit()
    if interrupted:
        raise KeyboardInterrupt


def _in_pool(run: RunConfig, todo: list[int], workers: int, scenes_per_worker: int, variant: str | None,
             scene_task: Callable[[RunConfig, int], Outcome] = worker_scene) -> Iterator[Outcome]:
    """`workers` spawned processes (fork would copy the parent's renderer and JIT state), each replaced after
    `scenes_per_worker` scenes; together their renderer threads use the usable cores once. Each scene runs as
    `scene_task(run, index)` in a worker."""
    threads = max(1, usable_cores() // workers)
    log.info("%d worker processes x %d renderer threads, each worker replaced after %d scenes",
             workers, threads, scenes_per_worker)
    queue = deque(todo)
    task = (scene_task, run)
    while queue:   # a new pool after a worker died; normally one pass
        with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=start_worker,
                                 initargs=(variant, threads, run.library, os.getpid()),
                                 max_tasks_per_child=scenes_per_worker) as pool:
            yield from _drain(pool, queue, workers, task)


def _progress_bar(total: int, progress: bool) -> tqdm:
    return tqdm(total=total, unit="scene", disable=not progress or not total, dynamic_ncols=True,
                bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} scenes [{elapsed}<{remaining}{postfix}]")


def run_local(recipe: Recipe, catalog: Catalog, seed: int, indices: Iterable[int], out: Path, header: dict,
              progress: bool = True, workers: int = 1, scenes_per_worker: int = 50,
              variant: str | None = None, ray: RayOptions | None = None, in_process: bool = True,
              scene_task: Callable[[RunConfig, int], Outcome] = worker_scene) -> list[Outcome]:
    """Generate `indices` into `out`. Complete scenes are skipped, so a killed run started again continues where
    it stopped; partial temp dirs from the killed run are removed first.

    workers=1 with `in_process` renders here, in order, with the backend already active in this process; otherwise
    a pool of `workers` processes activates `variant` itself (None: choose as `backend.activate` does). The command
    line always uses the pool: Ctrl-C then reaches only the parent, never a render in progress (Mitsuba would end
    it early and return the partial image). With `ray`, the scenes run as Ray tasks instead (ray_executor.py) and
    `workers` is not used.

    `scene_task` is what a pool worker runs per scene (a picklable module-level function, or a partial of one):
    worker_scene, or a wrapper of it; the long-run benchmark's wraps it to inject faults into chosen scenes
    (tools/longrun.py). Not used in process or with Ray."""
    out = out if is_url(out) else Path(out)
    indices = list(indices)
    recipe_hash = recipe.digest()
    check_same_dataset(out, recipe_hash, seed)
    run = RunConfig(recipe, seed, out, recipe_hash, catalog.library)
    try:
        write_classes(out, dataset_classes(catalog))
    except ValueError as e:
        raise DatasetMismatch(str(e)) from None
    if is_url(out):
        complete = destination.complete_indices(out)
        todo = [i for i in indices if i not in complete]
    else:
        removed = remove_stale_temps(out)
        if removed:
            log.info("removed %d incomplete scene dir(s) left by an earlier run", removed)
        todo = [i for i in indices if not is_complete(out, i)]
    if len(todo) < len(indices):
        log.info("%d of %d scenes already complete in %s: skipping them", len(indices) - len(todo), len(indices), out)
    workers = max(1, min(workers, len(todo)))
    runlog = RunLog(out, {**header, "scenes": len(indices), "todo": len(todo), "workers": workers,
                          "executor": "ray" if ray else "local"})
    if ray is not None:
        scenes = in_ray(run, todo, ray, scenes_per_worker, variant or choose().variant)
    elif workers == 1 and in_process:
        scenes = _in_process(run, catalog, todo)
    else:
        scenes = _in_pool(run, todo, workers, scenes_per_worker, variant, scene_task)
    outcomes = []
    started = time.perf_counter()
    bar = _progress_bar(len(todo), progress)
    try:
        for outcome in scenes:
            outcomes.append(outcome)
            runlog.scene(outcome)
            if not outcome.ok:
                log.warning("scene %d failed after %d attempts: %s", outcome.index, outcome.attempts, outcome.error)
            bar.update(1)
            bar.set_postfix_str(f"{60 * len(outcomes) / (time.perf_counter() - started):.2f} scenes/min", refresh=True)
    finally:
        bar.close()
        scenes.close()
        if not is_url(out):
            remove_stale_temps(out)   # left by a killed run's orphaned workers that died while this run worked
        failed = [o.index for o in outcomes if not o.ok]
        runlog.close({"done": sum(o.ok for o in outcomes), "failed": failed,
                      "seconds": time.perf_counter() - started})
    return outcomes
