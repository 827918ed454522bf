"""`make bench`, scale figures (the scale issue): for the tote recipe at its defaults and a default run (one worker
per core), seconds per scene and per megapixel-sample, the share of a scene's time outside the path tracer, the
speed-up from 1 to 2 workers, the kernel compile share of later scenes in one process, and peak RSS of one worker
at 768x768 and at 2448x2048, 64 spp.
The overhead is given three ways: per scene after each worker's first (overhead_fraction), over a whole worker
life of the pool's default 50 scenes including the worker's start-up and first scene
(overhead_fraction_with_startup, from the run log's times; life_overhead), and over the benchmark's own short
runs start to end (overhead_fraction_whole_run: 1 - render seconds / (workers x wall)).
Prints figures and records them in bench/results.json (section "scale"); asserts nothing.

Usage: python tools/bench_scale.py [--scenes 6] [--rounds 3] [--no-large] [--resolution WxH] [--spp N]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import begin, record  # noqa: E402

from datagen.assets import load_catalog
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, settle
from datagen.recipe.models import load_recipe
from datagen.render import backend
from datagen.run.local import default_workers, run_local
from datagen.run.pipeline import Timer, render_spec

ROOT = Path(__file__).resolve().parent.parent
SCENES_PER_WORKER = 50     # run_local's and `datagen render`'s default: a worker's life
RECIPE = ROOT / "scenes" / "tote.yaml"
JIT_SCRIPT = """
import json, sys
sys.path.insert(0, sys.argv[1])
from bench_scale import RECIPE, jit_figures
from datagen.render import backend
from datagen.assets import load_catalog
from datagen.recipe.models import load_recipe
backend.activate(None)
print(json.dumps(jit_figures(load_recipe(RECIPE), load_catalog(), 4)))
"""
RSS_SCRIPT = """
import resource, sys
from pathlib import Path
from datagen.render import backend
from datagen.assets import load_catalog
from datagen.run.local import run_local
from datagen.recipe.models import load_recipe
backend.activate(None)
w, h = (int(v) for v in sys.argv[2].split("x"))
recipe = load_recipe(sys.argv[1]).with_overrides(spp=int(sys.argv[4]), resolution=(w, h))
run_local(recipe, load_catalog(), 0, [0], Path(sys.argv[3]), {}, progress=False)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _steady(outcomes) -> list:
    """Scenes after each worker's first (which compiles the kernels: jit_figures measures that separately)."""
    seen, later = set(), []
    for o in outcomes:
        if o.ok and (o.host, o.worker) in seen:
            later.append(o)
        seen.add((o.host, o.worker))
    return later


def stage_figures(outcomes, wall: float, recipe, workers: int) -> dict:
    """From a default run (`workers` processes, cores / workers renderer threads each): per-scene seconds of each
    stage in the worker that ran it, the path tracer's share of them, and the run's wall seconds per scene."""
    ok = _steady(outcomes)
    stages = {k: sum(o.seconds.get(k, 0.0) for o in ok) / len(ok) for k in sorted({k for o in ok for k in o.seconds})}
    total = sum(stages.values())
    width, height = recipe.camera.resolution
    per_scene = wall / len(outcomes)
    return {"seconds_per_scene": per_scene, "render_seconds_per_scene": stages["render"],
            "overhead_fraction": 1 - stages["render"] / total, "workers": workers,
            "seconds_per_megapixel_sample": per_scene / (width * height * recipe.render.spp / 1e6),
            "stage_seconds": stages}


def life_overhead(records: list[dict], started: float, scenes_per_worker: int) -> float:
    """The share of a worker's whole life that is not path tracing, at `scenes_per_worker` scenes per life (the
    pool's default, 50): start-up (spawn, imports, variant, catalog) and its first scene (kernel palette, compile)
    from the run log's time of that worker's first scene less the run's start, later scenes from the gaps
    between its consecutive scenes (wall, so the hand-over between parent and worker counts too); the path
    tracer's seconds from each scene's `render` stage. Mean over the run's workers."""
    by_worker: dict[int, list[dict]] = {}
    for r in sorted(records, key=lambda r: r["time"]):
        if r.get("outcome") == "ok":
            by_worker.setdefault(r["worker"], []).append(r)
    shares = []
    for scenes in by_worker.values():
        if len(scenes) < 2:
            continue
        gaps = [b["time"] - a["time"] for a, b in zip(scenes, scenes[1:])]
        later_render = sum(r["seconds"]["render"] for r in scenes[1:]) / (len(scenes) - 1)
        life = (scenes[0]["time"] - started) + (scenes_per_worker - 1) * sum(gaps) / len(gaps)
        render = scenes[0]["seconds"]["render"] + (scenes_per_worker - 1) * later_render
        shares.append(1 - render / life)
    return sum(shares) / len(shares)


def one_process_overhead(recipe, catalog, scenes: int) -> dict:
    """The same share in one process whose renderer has every core: serial stages then weigh twice as much."""
    with tempfile.TemporaryDirectory() as tmp:
        run_local(recipe, catalog, 999, [0], Path(tmp) / "warm", {}, progress=False)
        outcomes = run_local(recipe, catalog, 0, list(range(scenes)), Path(tmp) / "run", {}, progress=False)
    ok = [o for o in outcomes if o.ok]
    render, total = (sum(o.seconds.get("render", 0.0) for o in ok), sum(sum(o.seconds.values()) for o in ok))
    return {"overhead_fraction_1_worker_all_threads": 1 - render / total}


def jit_figures(recipe, catalog, scenes: int) -> dict:
    """Kernel compile share of each scene rendered in one process, from Dr.Jit's kernel history: code
    generation plus LLVM compilation of every kernel the scene launched, over the render's wall time. Scene 0
    is the first, the others are 'later'. The process holds the recipe's kernel palette first, as a worker
    does (kernel_palette.py), so later scenes reuse scene 0's kernels. Dr.Jit also keeps compiled kernels on
    disk (~/.drjit), so a fresh worker's first scene compiles little once any process on the machine has
    rendered the recipe."""
    import drjit as dr

    from datagen.render import kernel_palette

    kernel_palette.hold(recipe, catalog)
    shares = []
    for index in range(scenes):
        spec = None
        for attempt in range(recipe.max_attempts):   # as the pipeline does: a rejected layout takes a sub-seed
            try:
                spec = settle(sample_scene(recipe, catalog, 0, index, attempt), recipe.physics, catalog)
                break
            except SceneRejected:
                continue
        if spec is None:
            continue
        timer = Timer()
        dr.set_flag(dr.JitFlag.KernelHistory, True)
        dr.kernel_history()   # reading it empties it
        try:
            render_spec(spec, catalog, timer)
            kernels = dr.kernel_history()
        finally:
            dr.set_flag(dr.JitFlag.KernelHistory, False)
        compile_ms = sum(k.get("codegen_time", 0.0) + k.get("backend_time", 0.0) for k in kernels)
        shares.append(compile_ms / 1000 / timer.seconds["render"])
    return {"jit_fraction_first_scene": shares[0], "jit_fraction_later_scenes": sum(shares[1:]) / max(len(shares) - 1, 1)}


def cold_jit_figures() -> dict:
    """jit_figures in a fresh process with an empty kernel cache directory (the first scene compiles everything),
    then in a second fresh process on that cache: the first scene of every later worker on the machine."""
    import os

    def run(cache: str) -> dict:
        done = subprocess.run([sys.executable, "-c", JIT_SCRIPT, str(Path(__file__).parent)], capture_output=True,
                              text=True, check=True, env={**os.environ, "DRJIT_CACHE_DIR": cache})
        return json.loads(done.stdout.strip().splitlines()[-1])

    with tempfile.TemporaryDirectory() as cache:
        cold = run(cache)
        warm = run(cache)
    return {**cold, "jit_fraction_first_scene_warm_cache": warm["jit_fraction_first_scene"]}


def worker_runs(recipe, catalog, scenes: int, variant: str, rounds: int) -> dict:
    """Each round renders the same 2 x `scenes` new scenes three ways, each starting its workers cold as the
    command line does: 1 worker on 1 core, 1 worker with both cores' threads, and the default 2 workers x 1
    thread.
    speedup_2_workers is the median over rounds of the 2-worker rate against the 1-core rate (how the executor
    scales with processes); rounds interleave because this shared machine's speed drifts between minutes.
    The stage figures come from the default runs."""
    import os
    import statistics

    cores = sorted(os.sched_getaffinity(0))
    configs = (("1x1", 1, cores[:1]), ("1x2", 1, cores[:2]), ("2x1", 2, cores[:2]))
    rates = {name: [] for name, *_ in configs}
    default_outcomes, default_seconds, life_shares, run_shares = [], 0.0, [], []
    for round_ in range(rounds):
        for name, workers, allowed in configs:
            os.sched_setaffinity(0, allowed)   # spawned workers inherit it: usable_cores() sets their threads
            try:
                with tempfile.TemporaryDirectory() as tmp:
                    todo = list(range(round_ * 2 * scenes, (round_ + 1) * 2 * scenes))
                    t0, started = time.perf_counter(), time.time()
                    outcomes = run_local(recipe, catalog, 0, todo, Path(tmp) / "run", {},
                                         progress=False, workers=workers, variant=variant, in_process=False)
                    seconds = time.perf_counter() - t0
                    if name == "2x1":
                        records = [json.loads(line) for log in (Path(tmp) / "run" / "runs").glob("*.jsonl")
                                   for line in log.read_text().splitlines()]
                        records = [r for r in records if r.get("event") == "scene"]
                        life_shares.append(life_overhead(records, started, SCENES_PER_WORKER))
                        run_shares.append(1 - sum(r["seconds"]["render"] for r in records) / (workers * seconds))
            finally:
                os.sched_setaffinity(0, cores)
            rates[name].append(len(todo) / seconds)
            if name == "2x1":
                default_outcomes += outcomes
                default_seconds += seconds
    ratios = [two / one for two, one in zip(rates["2x1"], rates["1x1"])]
    threaded = [two / one for two, one in zip(rates["2x1"], rates["1x2"])]
    return {**stage_figures(default_outcomes, default_seconds, recipe, 2),
            "overhead_fraction_with_startup": statistics.median(life_shares),
            "overhead_fraction_with_startup_rounds": life_shares,
            "overhead_fraction_whole_run": statistics.median(run_shares),
            "overhead_fraction_whole_run_rounds": run_shares,
            "scenes_per_hour_1_worker_1_core": 3600 * statistics.median(rates["1x1"]),
            "scenes_per_hour_1_worker_2_threads": 3600 * statistics.median(rates["1x2"]),
            "scenes_per_hour_2_workers": 3600 * statistics.median(rates["2x1"]),
            "speedup_2_workers": statistics.median(ratios), "speedup_2_workers_rounds": ratios,
            "speedup_2_workers_vs_1_worker_2_threads": statistics.median(threaded),
            "speedup_2_workers_vs_1_worker_2_threads_rounds": threaded}


def peak_rss_gb(resolution: str, spp: int) -> float:
    """Peak RSS of one worker process rendering one tote scene at `resolution` and `spp`.

    From 2^24 samples a render goes in launches of at most that many (render/loop.py, FLOATS_PER_LAUNCH), so a
    larger spp adds launches, not memory: 2448x2048 at 16 spp peaked at 3.884 GB, at 64 spp at 3.882 GB, in 160 s
    against 436 s. The bench renders it at 16 spp; 768x768 stays at 64 spp (9.4 M samples at 16 spp, under the
    cap: 1.38 GB against 1.50 GB)."""
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([sys.executable, "-c", RSS_SCRIPT, str(RECIPE), resolution, tmp, str(spp)],
                              capture_output=True, text=True, check=True)
    return int(done.stdout.split()[-1]) / 2**20


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=6, help="scenes per worker in the 2-worker runs")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds of the worker runs")
    ap.add_argument("--no-large", action="store_true", help="skip the 2448x2048 peak-RSS render (minutes)")
    ap.add_argument("--no-jit", action="store_true", help="skip the cold and warm kernel-cache processes")
    ap.add_argument("--resolution", default=None, help="override tote.yaml's (the worker runs only)")
    ap.add_argument("--spp", type=int, default=None, help="override tote.yaml's (the worker runs only)")
    args = ap.parse_args()
    if args.scenes < 2:   # a worker's later scenes are timed from the gaps between its scenes
        ap.error("--scenes must be at least 2 (scenes per worker in each run)")
    began = begin()
    chosen = backend.activate(None)
    recipe = load_recipe(RECIPE)
    if args.resolution or args.spp:
        size = tuple(int(v) for v in args.resolution.split("x")) if args.resolution else None
        recipe = recipe.with_overrides(spp=args.spp, resolution=size)
    catalog = load_catalog()
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))
    if default_workers(chosen.variant) != 2:
        print(f"note: this machine's default is {default_workers(chosen.variant)} workers; the figures use 2")
    results = {"variant": chosen.variant,
               **({} if args.no_jit else cold_jit_figures()),
               **worker_runs(recipe, catalog, args.scenes, chosen.variant, args.rounds),
               **one_process_overhead(recipe, catalog, 4),
               "peak_rss_gb_768": peak_rss_gb("768x768", 64) if not args.no_large else None}
    if not args.no_large:
        results["peak_rss_gb_2448x2048"] = peak_rss_gb("2448x2048", 16)   # as much memory as 64 spp
    print(f"scale figures, tote.yaml at {recipe.camera.resolution[0]}x{recipe.camera.resolution[1]}, "
          f"{recipe.render.spp} spp ({chosen.variant}):")
    for key, value in results.items():
        if key != "stage_seconds" and value is not None:
            shown = value if isinstance(value, str) else (
                " ".join(f"{v:.3g}" for v in value) if isinstance(value, list) else f"{value:.4g}")
            print(f"  {key:<40} {shown}")
    print("  stages: " + ", ".join(f"{k} {v:.3f} s" for k, v in results["stage_seconds"].items()))
    width, height = recipe.camera.resolution
    record("scale", results, {
        "recipe": "tote.yaml", "resolution": [width, height], "spp": recipe.render.spp,
        "scenes_per_worker_in_runs": args.scenes, "rounds": args.rounds, "life_scenes_per_worker": SCENES_PER_WORKER,
        "timing": "wall seconds; each round runs 1 worker on 1 core, 1 worker x 2 threads and 2 workers x 1 "
                  "thread back to back, each starting its workers cold; medians over rounds"}, began)

if __name__ == "__main__":
    main()
