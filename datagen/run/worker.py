"""One scene task as every executor runs it (here, in a pool worker, in a Ray task): the scene into OUT (staged and
uploaded for a URL), stamped with the host, process and peak memory that made it; and the set-up of a spawned
worker process."""
from __future__ import annotations

import functools
import os
import resource
import signal
import socket
import sys
import time
from dataclasses import replace
from pathlib import Path

from datagen.assets import Catalog, load_catalog
from datagen.render import backend
from datagen.run.config import RunConfig
from datagen.run.pipeline import Outcome, generate_scene
from datagen.scene_dir import destination
from datagen.scene_dir.destination import is_url


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, in MB (ru_maxrss is KiB on Linux, bytes on macOS)."""
    kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / (1024 if sys.platform == "darwin" else 1)
    return round(kib / 1024, 1)


def make_scene(run: RunConfig, catalog: Catalog, index: int) -> Outcome:
    """generate_scene into OUT; for a URL, into a local staging folder that is then uploaded (destination.py). The
    renderer's cached memory is released after each scene, so a long-lived worker holds no more than one needs."""
    try:
        return _make_scene(run, catalog, index)
    finally:
        backend.release_memory()


def _make_scene(run: RunConfig, catalog: Catalog, index: int) -> Outcome:
    out = run.out
    if not is_url(out):
        return generate_scene(run.recipe, catalog, run.seed, index, Path(out), run.recipe_hash)
    with destination.staging_dir() as stage:
        outcome = generate_scene(run.recipe, catalog, run.seed, index, Path(stage), run.recipe_hash)
        if not outcome.ok:
            return outcome
        t0 = time.perf_counter()
        try:
            destination.publish_scene(Path(stage), out, index)
        except Exception as e:  # noqa: BLE001 - a failed upload fails this scene, not the run
            return replace(outcome, ok=False, error=f"upload to {out}: {type(e).__name__}: {e}")
        return replace(outcome, seconds={**outcome.seconds, "upload": time.perf_counter() - t0})


def with_process(outcome: Outcome) -> Outcome:
    """The outcome, stamped with the host and process that made it and that process's peak memory."""
    return replace(outcome, host=socket.gethostname(), worker=os.getpid(), peak_rss_mb=peak_rss_mb())


@functools.lru_cache(maxsize=1)
def worker_catalog(library: Path | None) -> Catalog:
    """The catalog, read once per worker process: a Catalog holds builder functions that cannot be pickled."""
    return load_catalog(library)


def _leave_terminal_group(parent: int) -> None:
    """Keep the terminal's Ctrl-C away from this worker, and die with the parent.

    Mitsuba catches SIGINT during a render and returns the partial image as if it were complete, which a worker
    would then write as a finished scene. So a worker leaves the terminal's process group: Ctrl-C reaches the
    parent alone, which stops handing out scenes and waits for the ones in flight. Linux kills the worker when its
    parent dies, so killing the parent (even with SIGKILL) still ends the whole run."""
    os.setpgrp()
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG
    if os.getppid() != parent:   # the parent died before prctl took effect
        os._exit(1)


def start_worker(variant: str | None, threads: int, library: Path | None, parent: int) -> None:
    """Pool initializer, once per worker process: the parent's Mitsuba variant (a spawned process starts bare),
    this worker's share of the cores for the renderer's threads, and the catalog."""

    _leave_terminal_group(parent)
    backend.activate(variant)
    backend.set_threads(threads)
    worker_catalog(library)


def worker_scene(run: RunConfig, index: int) -> Outcome:
    """One pool task: scene `index`, start to finish, in the worker process."""
    return with_process(make_scene(run, worker_catalog(run.library), index))


