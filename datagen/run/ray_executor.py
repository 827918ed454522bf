"""The Ray executor: the local pool's scene tasks, scheduled on a Ray cluster (or a Ray started on this machine).

A task is one scene, start to finish, on whichever node Ray picks; it writes the scene directory to OUT itself,
so OUT must be a path every node sees the same (a shared filesystem), or an fsspec URL (see destination.py).
Each task asks Ray for `cpus_per_task` CPUs (the renderer's threads in that task) and, on a CUDA variant, one
GPU. Ray re-runs a task whose worker process or node died (`max_retries`); a scene that fails inside the task is
retried by the pipeline itself with a derived sub-seed, as in the pool. A worker process exits after
`scenes_per_worker` scenes (Ray's max_calls), as pool workers are replaced. Scene i depends only on the seed and
i, so Ray and the pool write the same bytes.
"""
from __future__ import annotations

import functools
import importlib.util
import logging
import os
from collections import deque
from dataclasses import dataclass
from typing import Iterator

from datagen.render import backend
from datagen.run.config import RunConfig
from datagen.run.pipeline import Outcome
from datagen.run.worker import worker_scene

log = logging.getLogger("datagen.executors")


@dataclass(frozen=True)
class RayOptions:
    address: str | None = None      # None: start Ray on this machine for the run; "auto" or HOST:PORT: join a cluster
    cpus_per_task: int = 1          # CPUs each scene task reserves (its renderer threads)
    max_retries: int = 3            # re-runs of a task whose worker process or node died
    num_cpus: int | None = None     # CPUs of a Ray started here (None: Ray counts them); ignored when joining


def ray_available() -> bool:
    return importlib.util.find_spec("ray") is not None


@functools.lru_cache(maxsize=None)
def _prepare_worker(variant: str) -> None:
    """Once per Ray worker process: the Mitsuba variant (a fresh worker starts bare, as a spawned one does), and
    out of the terminal's process group. Mitsuba ends a render early on SIGINT and returns the partial image, so
    a Ctrl-C meant for the driver must not reach a worker of a Ray this machine started."""
    try:
        os.setpgrp()
    except OSError:   # already a session or group leader: no terminal's Ctrl-C reaches it anyway
        pass
    backend.activate(variant)


def _ray_scene(run: RunConfig, variant: str, threads: int, index: int) -> Outcome:
    """One Ray task, run in a Ray worker process: the backend once per process, then the scene as a pool task."""
    _prepare_worker(variant)
    backend.set_threads(threads)
    return worker_scene(run, index)


def _connect(options: RayOptions) -> bool:
    """Join the cluster, or start Ray here; True when this call started it (and so must stop it)."""
    import ray

    if ray.is_initialized():
        return False
    # workers inherit this process's environment: DRJIT_LIBLLVM_PATH (set by backend.choose), DATAGEN_CACHE, ...
    env = {k: v for k, v in os.environ.items() if k.startswith(("DATAGEN_", "DRJIT_"))}
    ray.init(address=options.address, num_cpus=options.num_cpus if options.address is None else None,
             include_dashboard=False, log_to_driver=False, configure_logging=False,
             runtime_env={"env_vars": env} if env else None)
    log.info("ray: %s, %s CPUs, %s GPUs", options.address or "started on this machine",
             ray.cluster_resources().get("CPU", 0), ray.cluster_resources().get("GPU", 0))
    return True


def in_ray(run: RunConfig, todo: list[int], options: RayOptions, scenes_per_worker: int, variant: str) -> Iterator[Outcome]:
    """Run `todo` as Ray tasks, a bounded number submitted at a time, yielding outcomes as scenes finish.
    Ctrl-C submits no more, lets the submitted ones finish, then raises KeyboardInterrupt."""
    import ray

    started = _connect(options)
    try:
        gpus = 1 if variant.startswith("cuda") else 0
        task = ray.remote(num_cpus=options.cpus_per_task, num_gpus=gpus, max_retries=options.max_retries,
                          max_calls=scenes_per_worker)(_ray_scene)
        run_ref = ray.put(run)
        slots = max(1, int(ray.cluster_resources().get("CPU", 1) // options.cpus_per_task))
        queue, running = deque(todo), {}

        def submit() -> None:
            index = queue.popleft()
            ref = task.remote(run_ref, variant,
                              options.cpus_per_task, index)
            running[ref] = index

        interrupted = False
        while queue or running:
            while queue and len(running) < 2 * slots:   # enough queued to keep every slot busy, not the whole run
                submit()
            try:
                done, _ = ray.wait(list(running), num_returns=1)
            except KeyboardInterrupt:
                if interrupted:
                    raise
                # no ray.cancel: it would interrupt running tasks too; the few submitted ones just finish
                log.warning("interrupted: finishing the %d scene(s) submitted, then stopping", len(running))
                interrupted = True
                queue.clear()
                continue
            for ref in done:
                index = running.pop(ref)
                try:
                    yield ray.get(ref)
                except ray.exceptions.RayError as e:   # the worker or node died more than max_retries times
                    yield Outcome(index, False, 0, {}, error=f"ray task failed: {type(e).__name__}: {e}")
        if interrupted:
            raise KeyboardInterrupt
    finally:
        if started:
            ray.shutdown()
