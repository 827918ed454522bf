"""The measuring worker process: set up as a pool worker is (run/worker.py: variant, renderer threads, catalog,
its own process group), pinned to one core on the CPU variants, and rendering each scene with the pipeline's
generate_scene, timed by a Timer that also books CPU seconds and the seconds Dr.Jit spent making kernels per
stage."""
from __future__ import annotations

import os
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from datagen.estimate.measurement import SceneTiming, Size
from datagen.render import compile_time
from datagen.run.config import RunConfig
from datagen.run.pipeline import Timer, generate_scene
from datagen.run.worker import start_worker, worker_catalog
from datagen.scene_dir.writer import scene_dir


class SceneFailed(RuntimeError):
    """A measured scene failed all its attempts: the estimate has no time for it."""


@dataclass
class EstimateTimer(Timer):
    """The pipeline's Timer (wall seconds per stage), plus per stage `cpu.seconds`, this process's CPU seconds
    (all its threads: on a shared machine they are what the scene cost, however long the worker waited for its
    core), and `compile_seconds`, Dr.Jit's kernel making in the stage (in the innermost stage open when the
    kernel was launched), read from the kernel history at every stage boundary."""
    cpu: Timer = field(default_factory=lambda: Timer(clock=time.process_time))
    compile_seconds: dict[str, float] = field(default_factory=dict)
    _open: list[str] = field(default_factory=list, repr=False)

    def _book(self) -> None:
        seconds = compile_time.take()
        if seconds and self._open:
            self.compile_seconds[self._open[-1]] = self.compile_seconds.get(self._open[-1], 0.0) + seconds

    @contextmanager
    def stage(self, name: str):
        self._book()   # what ran before this stage opened belongs to the enclosing one
        self._open.append(name)
        try:
            with super().stage(name), self.cpu.stage(name):
                yield
        finally:
            self._book()
            self._open.pop()


def start(variant: str | None, threads: int, core: int | None, library: Path | None, parent: int) -> None:
    """Pool initializer: one core (`core`) before anything starts threads (OIDN, OpenCV and numpy start their
    own), then the pool worker's own set-up, then the kernel history."""
    if core is not None:
        os.sched_setaffinity(0, {core})
    start_worker(variant, threads, library, parent)
    compile_time.start()


def directory_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in Path(path).rglob("*") if p.is_file())


def measure_scene(run: RunConfig, index: int) -> SceneTiming:
    """Scene `index` of the run into run.out, as a run makes it; its stage and kernel seconds and bytes."""
    timer = EstimateTimer()
    outcome = generate_scene(run.recipe, worker_catalog(run.library), run.seed, index, Path(run.out),
                             run.recipe_hash, timer)
    if not outcome.ok:
        raise SceneFailed(f"scene {index} failed in every attempt: {outcome.error}")
    return SceneTiming(index, Size.of(run.recipe), dict(timer.seconds), dict(timer.cpu.seconds),
                       dict(timer.compile_seconds), directory_bytes(scene_dir(Path(run.out), index)),
                       time.process_time())
