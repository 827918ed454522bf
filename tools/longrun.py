"""The long run's parts (tools/bench_longrun.py runs them; tests/e2e/test_longrun.py runs 20 scenes of the same):
a library with one corrupted asset, the faults injected into chosen scenes of a real pool run, a sampler of
every worker's resident memory, and the figures drawn from the samples and the run log.

Faults are real failures through the real pipeline in a spawned pool worker, not mocked outcomes:
- bad asset: the scene draws its items from `duck_truncated`, a copy of the bundled duck in the run's asset
  library whose render.npz is cut to half its bytes (the storage layer raises AssetError naming the folder);
- physics: the scene's step budget is below the settle loop's minimum (0.25 s of simulated time), so PyBullet
  never reports the items at rest and every attempt is rejected ("items still moving after N steps").
Every other scene runs the recipe unchanged, and all scenes share one RunConfig (recipe hash, library, OUT).
"""
from __future__ import annotations

import json
import os
import shutil
import threading
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from datagen.recipe.models import Recipe
from datagen.run.config import RunConfig
from datagen.run.pipeline import Outcome
from datagen.run.worker import worker_scene

BAD_ASSET = "duck_truncated"


def corrupt_library(catalog, library: Path) -> Path:
    """`library` with BAD_ASSET: the bundled duck's stored entry under a new id, its render arrays truncated."""
    source = catalog.item("duck")
    if source.materialise is not None:
        source.materialise()
    target = library / BAD_ASSET
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(source.folder, target)
    entry = json.loads((target / "asset.json").read_text())
    (target / "asset.json").write_text(json.dumps({**entry, "asset_id": BAD_ASSET}, indent=1) + "\n")
    arrays = target / "render.npz"
    data = arrays.read_bytes()
    arrays.write_bytes(data[: len(data) // 2])
    return library


@dataclass(frozen=True)
class Faults:
    """Scene indices that get a fault; picklable, so a pool worker receives it with each task."""

    bad_asset: tuple[int, ...] = ()
    physics: tuple[int, ...] = ()

    def recipe_for(self, recipe: Recipe, index: int) -> Recipe:
        if index in self.bad_asset:
            return recipe.model_copy(update={"objects": recipe.objects.model_copy(update={"pool": (BAD_ASSET,)})})
        if index in self.physics:
            too_few = max(1, int(0.25 / recipe.physics.time_step) // 2)
            return recipe.model_copy(update={"physics": recipe.physics.model_copy(
                update={"max_steps": too_few, "check_every": 1})})
        return recipe


def faulty_scene(faults: Faults, run: RunConfig, index: int) -> Outcome:
    """The pool's scene task with faults: worker_scene, on the faulty recipe for the chosen indices."""
    recipe = faults.recipe_for(run.recipe, index)
    return worker_scene(run if recipe is run.recipe else replace(run, recipe=recipe), index)


TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def _rss_and_cpu(pid: int) -> tuple[float, float] | None:
    """(VmRSS in MB, user + system CPU seconds so far) of a process, or None once it has gone."""
    try:
        rss = next(int(line.split()[1]) / 1024 for line in Path(f"/proc/{pid}/status").read_text().splitlines()
                   if line.startswith("VmRSS:"))
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return rss, (int(fields[11]) + int(fields[12])) / TICKS
    except (OSError, StopIteration, ValueError, IndexError):
        return None


def _pool_workers(parent: int) -> list[int]:
    """Spawned pool workers of `parent` (its children running multiprocessing's spawn_main)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
            if ppid == parent and b"spawn_main" in (stat.parent / "cmdline").read_bytes():
                found.append(int(stat.parent.name))
        except (OSError, ValueError, IndexError):
            continue
    return found


@dataclass
class MemorySampler:
    """A thread reading VmRSS and CPU seconds of this process and of each pool worker every `every` seconds
    (Linux /proc)."""

    every: float = 1.0
    samples: list[tuple[float, int, float, float]] = field(default_factory=list)   # (time, pid, MB, CPU s); pid 0: parent
    _stop: threading.Event = field(default_factory=threading.Event)
    _thread: threading.Thread | None = None

    def __enter__(self) -> "MemorySampler":
        def loop() -> None:
            me = os.getpid()
            while not self._stop.wait(self.every):
                now = time.time()
                for pid in [me, *_pool_workers(me)]:
                    read = _rss_and_cpu(pid)
                    if read is not None:
                        self.samples.append((now, 0 if pid == me else pid, *read))

        self._thread = threading.Thread(target=loop, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


def scene_records(out: Path) -> list[dict]:
    return [r for path in sorted((Path(out) / "runs").glob("*.jsonl")) for line in path.read_text().splitlines()
            if (r := json.loads(line)).get("event") == "scene"]


def _slope_per_100(x: np.ndarray, y: np.ndarray) -> float | None:
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    return float(np.polyfit(x, y, 1)[0] * 100)


PROFILE_AT = (1, 10, 25, 49)   # scenes finished by a worker at which its RSS is reported (medians over workers)
FIT_FROM = 10   # a worker's slope is fitted from its 10th finished scene: the first ones hold warm-up (+25 MB by scene 5)


def memory_figures(samples: list[tuple[float, int, float, float]], scenes: list[dict]) -> dict:
    """RSS slopes in MB per 100 scenes. A worker's samples are placed against the scenes it had finished by then
    (from the run log's times); its slope is fitted over its life from its FIT_FROM-th finished scene on (start-up,
    kernel compile and the warm-up of the first scenes left out), for lives of 2 x FIT_FROM scenes or more, so it
    is growth within one worker's life. The parent's samples are
    placed against all scenes finished; the slope over the second half of each life is given too. Also each worker's RSS after its last scene against its generation
    (recycling hides a leak inside one life but not a growth from one worker to the next)."""
    by_worker: dict[int, list[float]] = {}
    for r in sorted(scenes, key=lambda r: r["time"]):
        by_worker.setdefault(r["worker"], []).append(r["time"])
    all_done = np.sort([r["time"] for r in scenes])
    slopes, late_slopes, lives, last_rss, first_seen, profile = [], [], [], [], [], {}
    for pid, done in by_worker.items():
        mine = [(t, mb) for t, p, mb, _ in samples if p == pid]
        if not mine:
            continue
        done = np.asarray(done)
        count = np.searchsorted(done, [t for t, _ in mine], side="right")
        rss = np.array([mb for _, mb in mine])
        keep = count >= 1
        lives.append(len(done))
        for k in PROFILE_AT:   # this worker's RSS once it had finished k scenes (mean of those samples)
            if (count == k).any():
                profile.setdefault(k, []).append(float(rss[count == k].mean()))
        first_seen.append(mine[0][0])
        last_rss.append(float(rss[keep][-1]) if keep.any() else float(rss[-1]))
        if len(done) >= 2 * FIT_FROM:
            fit = count >= FIT_FROM
            slope = _slope_per_100(count[fit].astype(float), rss[fit])
            if slope is not None:
                slopes.append(slope)
            # the second half of the life alone: growth that is warm-up (caches filling) flattens here, a leak not
            late = count >= len(done) / 2
            slope = _slope_per_100(count[late].astype(float), rss[late])
            if slope is not None:
                late_slopes.append(slope)
    parent = [(t, mb) for t, p, mb, _ in samples if p == 0]
    parent_x = np.searchsorted(all_done, [t for t, _ in parent], side="right").astype(float)
    parent_y = np.array([mb for _, mb in parent])
    late = parent_x >= 1
    order = np.argsort(first_seen)
    generations = np.arange(len(order), dtype=float)
    worker_rss = [mb for _, p, mb, _ in samples if p != 0]
    return {
        "workers_seen": len(lives), "scenes_per_worker_life_median": float(np.median(lives)) if lives else None,
        "worker_rss_slope_mb_per_100_scenes_median": float(np.median(slopes)) if slopes else None,
        "worker_rss_slope_mb_per_100_scenes_max": float(np.max(slopes)) if slopes else None,
        "worker_rss_slopes_fitted": len(slopes),
        "worker_rss_late_half_slope_mb_per_100_scenes_median": float(np.median(late_slopes)) if late_slopes else None,
        "worker_rss_mb_median": float(np.median(worker_rss)) if worker_rss else None,
        "worker_rss_mb_after_scenes": {str(k): float(np.median(v)) for k, v in sorted(profile.items())},
        "worker_rss_mb_max": float(np.max(worker_rss)) if worker_rss else None,
        "worker_last_rss_slope_mb_per_generation": (float(np.polyfit(generations, np.asarray(last_rss)[order], 1)[0])
                                                    if len(order) >= 3 else None),
        "parent_rss_slope_mb_per_100_scenes": _slope_per_100(parent_x[late], parent_y[late]),
        "parent_rss_mb_max": float(parent_y.max()) if len(parent_y) else None,
    }


def _cpu_between(samples, a: float, b: float) -> float:
    """Worker CPU seconds spent between times a and b, from each worker's cumulative CPU samples (a worker's
    last second before it exits is not seen: under 1 s per worker life)."""
    total = 0.0
    by_pid: dict[int, list[tuple[float, float]]] = {}
    for t, pid, _, cpu in samples:
        if pid != 0:
            by_pid.setdefault(pid, []).append((t, cpu))
    for series in by_pid.values():
        at = lambda when: next((c for t, c in reversed(series) if t <= when), 0.0)  # noqa: E731
        total += at(b) - at(a)
    return total


def rate_figures(scenes: list[dict], started: float, samples=(), window: int = 100) -> dict:
    """Scenes per hour in consecutive windows of `window` finished scenes (failed ones count: they take a slot
    too); the first window starts at the run's start, so it holds the workers' start-up and first scenes. A run
    of fewer than 4 windows uses windows of a quarter of its scenes. With CPU samples, also the workers' CPU
    seconds per scene in each window: on a shared machine the wall rate follows the other jobs' load, the CPU
    cost much less."""
    times = np.sort([r["time"] for r in scenes])
    window = max(1, min(window, len(times) // 4))
    edges = [started] + [float(times[k - 1]) for k in range(window, len(times) + 1, window)]
    rates = [3600 * window / (b - a) for a, b in zip(edges, edges[1:]) if b > a]
    cpu = [_cpu_between(samples, a, b) / window for a, b in zip(edges, edges[1:])] if samples else []
    steady = rates[1:] if len(rates) > 2 else rates
    steady_cpu = cpu[1:] if len(cpu) > 2 else cpu
    return {"window_scenes": window, "scenes_per_hour_windows": rates,
            "scenes_per_hour_steady_median": float(np.median(steady)) if steady else None,
            "scenes_per_hour_steady_spread": float(np.ptp(steady)) if steady else None,
            "scenes_per_hour_overall": 3600 * len(times) / (times[-1] - started) if len(times) else None,
            "worker_cpu_seconds_per_scene_windows": cpu,
            "worker_cpu_seconds_per_scene_steady_median": float(np.median(steady_cpu)) if steady_cpu else None,
            "worker_cpu_seconds_per_scene_steady_spread": float(np.ptp(steady_cpu)) if steady_cpu else None}
