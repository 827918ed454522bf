"""N scenes on W workers: wall time, busy hours (CPU or GPU) and disk, from one scene's cost (model.py).

A worker renders at the measured one-core (or one-GPU) rate while workers <= cores; with more workers than
cores each goes slower by workers / cores, so scenes per hour grow with min(workers, cores). The scenes are
shared out evenly, and each worker process pays the one-off again after every `scenes_per_worker` scenes (a run
replaces its workers so; `render --scenes-per-worker`).
"""
from __future__ import annotations

from dataclasses import dataclass
from math import ceil

from datagen.estimate.model import SceneCost


@dataclass(frozen=True)
class Projection:
    scenes: int
    workers: int              # after a run's own cut to at most one per scene
    cores: int                # the cores (or GPUs) the workers share
    worker_starts: int        # worker processes started over the run, all workers together
    wall_seconds: float
    busy_hours: float         # core-hours (or GPU-hours): the work, whatever the number of workers
    disk_bytes: float

    @property
    def scenes_per_hour(self) -> float:
        return 3600 * self.scenes / self.wall_seconds if self.wall_seconds > 0 else float("inf")


def _starts(scenes: int, scenes_per_worker: int) -> int:
    return ceil(scenes / scenes_per_worker)


def project(cost: SceneCost, scenes: int, workers: int, cores: int, scenes_per_worker: int) -> Projection:
    workers = max(1, min(workers, scenes))
    slowdown = max(1.0, workers / cores)
    few, extra = divmod(scenes, workers)          # `extra` workers get one scene more
    busiest = few + (extra > 0)
    wall = (busiest * cost.seconds + _starts(busiest, scenes_per_worker) * cost.one_off_seconds) * slowdown
    starts = extra * _starts(few + 1, scenes_per_worker) + (workers - extra) * _starts(few, scenes_per_worker)
    busy = (scenes * cost.seconds + starts * cost.one_off_seconds) / 3600
    return Projection(scenes, workers, cores, starts, wall, busy, scenes * cost.bytes)
