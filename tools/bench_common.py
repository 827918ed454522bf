"""What the benchmarks share: timing (wall and CPU seconds of this process, every thread), interleaved repeats
summarised as median and spread, references from stock `path` cached by a hash of scene and code, relMSE, the
time to a target error along a series, and merging figures into bench/results.json with how they were made."""
from __future__ import annotations

import hashlib
import json
import platform
import subprocess
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results.json"
CACHE = ROOT / ".cache" / "bench-references"
EPS = 1e-2


def timed(fn):
    """(result, wall seconds, CPU seconds of this process): CPU time counts the renderer's threads and is less
    moved than wall time by other jobs on a shared machine."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def spread(values) -> dict:
    """Median, min, max and the count of a list of measurements."""
    v = [float(x) for x in values]
    return {"median": float(np.median(v)), "min": min(v), "max": max(v), "n": len(v)}


def rel_mse(x: np.ndarray, ref: np.ndarray, mask: np.ndarray | None = None) -> float:
    """mean of (X - R)^2 / (R^2 + 0.01) over the pixels (in `mask`) and channels."""
    err = (x - ref) ** 2 / (ref ** 2 + EPS)
    return float(err[mask].mean() if mask is not None else err.mean())


def seconds_to(points: list[tuple[float, float]], target: float) -> tuple[float, bool]:
    """(seconds, extrapolated) at which relMSE reaches `target`, from (seconds, relMSE) points: log-log between
    the two points around it, else relMSE ~ 1 / seconds from the nearest end (marked extrapolated)."""
    points = sorted(points)
    for (t0, e0), (t1, e1) in zip(points, points[1:]):
        if e0 >= target >= e1 and e0 > e1:
            k = np.log(e0 / e1) / np.log(t1 / t0)
            return float(t0 * (e0 / target) ** (1 / k)), False
    t, e = points[-1] if points[-1][1] > target else points[0]
    return float(t * e / target), True


# datagen's own BSDF plugins (render/bsdfs.py) can sit in a stock `path` scene: their source is part of what a
# reference renders. No other datagen plugin (its integrators) may: scene_digest refuses one.
PLUGIN_SOURCES = {"datagen_dielectric": "bsdfs.py", "datagen_thindielectric": "bsdfs.py",
                  "datagen_blendbsdf": "bsdfs.py"}


def scene_digest(scene: dict) -> str:
    """sha256 of what a stock `path` reference of `scene` (a plain scene dict) renders: the dict itself (canonical
    JSON, arrays and the files it names by the sha256 of their bytes, so a clone elsewhere shares the cache) and
    the source of the datagen BSDF plugins it uses. A reference is rendered again when any of them changes, and
    only then: a change to datagen's integrator, denoiser or guides (the code under test) keeps the references."""
    plugins = set()

    def plain(value):
        if isinstance(value, dict):
            kind = value.get("type")
            if isinstance(kind, str) and kind.startswith("datagen_"):
                if kind not in PLUGIN_SOURCES:
                    raise ValueError(f"scene_digest: {kind} is datagen code under test, not a reference's")
                plugins.add(PLUGIN_SOURCES[kind])
            return {str(k): (f"file {hashlib.sha256(Path(v).read_bytes()).hexdigest()}"
                             if k == "filename" and isinstance(v, str) else plain(v)) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        if isinstance(value, np.ndarray):
            return f"array {value.dtype} {value.shape} {hashlib.sha256(value.tobytes()).hexdigest()}"
        if isinstance(value, (str, int, float, bool)) or value is None:
            return value
        return repr(value)

    h = hashlib.sha256(json.dumps(plain(scene), sort_keys=True).encode())
    for source in sorted(plugins):
        h.update((ROOT / "datagen" / "render" / source).read_bytes())
    return h.hexdigest()


def cache_file(identity: str) -> Path:
    return CACHE / f"{hashlib.sha256(identity.encode()).hexdigest()[:20]}.npz"


def is_cached(identity: str) -> bool:
    return cache_file(identity).is_file()


def cached_reference(identity: str, render_half) -> tuple[np.ndarray, np.ndarray, bool]:
    """(image, its own relMSE per pixel, was cached): two independent halves render_half(seed) averaged; the
    noise estimate is (A - B)^2 / 4 / (R^2 + 0.01). Cached in .cache/bench-references/ under sha256(identity),
    where identity names the scene (scene_digest), the spp and Mitsuba's version and variant."""
    cached = cache_file(identity)
    if cached.is_file():
        data = np.load(cached)
        return data["image"], data["noise"], True
    a, b = render_half(10_001), render_half(20_002)
    image = (a + b) / 2
    noise = ((a - b) ** 2 / 4 / (image ** 2 + EPS)).mean(axis=-1)
    cached.parent.mkdir(parents=True, exist_ok=True)
    tmp = cached.with_name(f".tmp-{time.time_ns()}-{cached.name}")
    np.savez(tmp, image=image, noise=noise)
    tmp.replace(cached)
    return image, noise, False


def git_commit() -> str:
    """HEAD's hash, with '+changes' when the work tree differs from it."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True).stdout.strip()
        return head + ("+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def load_1min() -> float | None:
    import os

    return os.getloadavg()[0] if hasattr(os, "getloadavg") else None


def begin() -> dict:
    """What a benchmark notes as it starts (record() adds it to its section): the time, the commit it runs and
    the machine's 1-minute load then (committing while it runs would otherwise name code it did not run)."""
    return {"started": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "commit": git_commit(),
            "load_1min_at_start": load_1min(), "tool_seconds_at_start": tool_seconds()}


def machine() -> dict:
    """CPU model, cores this process may use, OS, Python, and the 1-minute load average as the run ends."""
    import os

    model = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                  if line.startswith("model name")), platform.processor()) if Path("/proc/cpuinfo").is_file() else \
        platform.processor()
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {"cpu": model, "cores": cores, "os": f"{platform.system()} {platform.release()}",
            "python": platform.python_version(), "load_1min_at_end": load_1min()}


def tool_seconds(since: dict | None = None) -> dict:
    """Wall seconds since this process started and its CPU seconds (its own and its finished children's); with
    `since` (an earlier reading), the seconds between the two: one section's, where a tool records several."""
    import os

    times = os.times()
    cpu = times.user + times.system + times.children_user + times.children_system
    try:
        start_ticks = int(Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()[19])
        uptime = float(Path("/proc/uptime").read_text().split()[0])
        wall = uptime - start_ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        wall = None
    if since is not None:
        wall = None if wall is None or since["wall"] is None else wall - since["wall"]
        cpu -= since["cpu"]
    return {"wall": wall, "cpu": cpu}


def record(section: str, figures: dict, how: dict, began: dict) -> None:
    """Merge one benchmark's figures into bench/results.json under `section`, with when (begin()'s start and
    now), where, which commit (as it began) and `how` (its settings); tools/bench_docs.py writes
    docs/benchmarks.md from this file."""
    import mitsuba as mi

    RESULTS.parent.mkdir(exist_ok=True)
    merged = json.loads(RESULTS.read_text()) if RESULTS.is_file() else {}
    merged[section] = {**began, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                       "machine": machine(), "mitsuba": f"{mi.__version__} {mi.variant()}", "how": how,
                       "tool_seconds": tool_seconds(began.get("tool_seconds_at_start")),
                       "figures": figures}
    tmp = RESULTS.with_name(f".tmp-{time.time_ns()}-results.json")
    tmp.write_text(json.dumps(merged, indent=1) + "\n")
    tmp.replace(RESULTS)
