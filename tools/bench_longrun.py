"""Long run (`make bench-longrun`, part of `make bench`): N scenes (default 1000) of a cheap recipe at a tiny
size through the local pool as `datagen render` runs it (spawned workers, one per core, each replaced after
the default 50 scenes), with one injected bad asset and one injected physics failure (tools/longrun.py).

Reports: each worker's resident memory (VmRSS from /proc, sampled every second) against the scenes it had
finished, as a slope in MB per 100 scenes (per worker life, from its 10th scene on), the parent's slope over the
whole run, scenes per hour in windows of 100 finished scenes (the first window holds start-up), and whether
both faults were recorded as failed (run log and `datagen report`) while every other scene completed.
Records the figures in bench/results.json (section "longrun"); asserts nothing, but exits 1 if the fault check
fails. Usage: python tools/bench_longrun.py [--scenes 1000] [--resolution 32x24] [--spp 1] [--keep OUT]
"""
from __future__ import annotations

import argparse
import functools
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import begin, record  # noqa: E402
from longrun import Faults, MemorySampler, corrupt_library, faulty_scene, memory_figures, rate_figures, scene_records  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.recipe.models import load_recipe  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.run.local import default_workers, run_local  # noqa: E402
from datagen.run.report import summarise  # noqa: E402
from datagen.scene_dir.writer import is_complete  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def long_run(recipe, scenes: int, workers: int, scenes_per_worker: int, variant: str, work: Path,
             faults: Faults, sample_every: float = 1.0) -> dict:
    """Run `scenes` scenes into work/out with `faults`; the figures and the fault check as a dict."""
    library = corrupt_library(load_catalog(), work / "library")
    catalog = load_catalog(library)
    out = work / "out"
    started = time.time()
    with MemorySampler(sample_every) as memory:
        outcomes = run_local(recipe, catalog, 0, range(scenes), out, {"recipe": "longrun"}, progress=False,
                             workers=workers, scenes_per_worker=scenes_per_worker, variant=variant,
                             in_process=False, scene_task=functools.partial(faulty_scene, faults))
    wall = time.time() - started
    records = scene_records(out)
    summary = summarise(out)
    injected = {**{i: "asset arrays unreadable" for i in faults.bad_asset},
                **{i: "items still moving" for i in faults.physics}}
    failed = {f["index"]: f["error"] or "" for f in summary["failures"]}
    others = [i for i in range(scenes) if i not in injected]
    check = {
        "faults_recorded": all(why in failed.get(i, "") for i, why in injected.items()),
        "only_faults_failed": set(failed) == set(injected),
        "others_complete": all(is_complete(out, i) for i in others),
        "faulty_scenes_absent": not any((out / "scenes" / f"{i:06d}").exists() for i in injected),
    }
    return {"scenes": scenes, "workers": workers, "scenes_per_worker": scenes_per_worker, "wall_seconds": wall,
            "done": summary["done"], "failed": summary["failed"], "ok_outcomes": sum(o.ok for o in outcomes),
            "failures": summary["failures"], "check": check, "rss_samples": len(memory.samples),
            "samples": memory.samples, "scene_times": [(r["time"], r["worker"]) for r in records], "started": started,
            **memory_figures(memory.samples, records), **rate_figures(records, started, memory.samples)}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=1000)
    ap.add_argument("--recipe", default=str(ROOT / "scenes" / "smoke.yaml"))
    ap.add_argument("--resolution", default="32x24")
    ap.add_argument("--spp", type=int, default=1)
    ap.add_argument("--workers", type=int, default=None, help="default: one per core, as `datagen render`")
    ap.add_argument("--scenes-per-worker", type=int, default=50, help="the pool's default (datagen render)")
    ap.add_argument("--keep", default=None, help="keep the run's output here (default: a temp folder, removed)")
    args = ap.parse_args()
    began = begin()
    chosen = backend.activate(None)
    w, h = (int(v) for v in args.resolution.split("x"))
    recipe = load_recipe(args.recipe).with_overrides(spp=args.spp, resolution=(w, h))
    workers = args.workers or default_workers(chosen.variant)
    faults = Faults(bad_asset=(args.scenes // 3,), physics=(2 * args.scenes // 3,))
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="datagen-longrun-"))
    try:
        fig = long_run(recipe, args.scenes, workers, args.scenes_per_worker, chosen.variant, work, faults)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    fig.update({"recipe": Path(args.recipe).name, "resolution": [w, h], "spp": args.spp, "variant": chosen.variant,
                "bad_asset_scene": faults.bad_asset[0], "physics_failure_scene": faults.physics[0]})
    print(f"long run: {fig['scenes']} scenes of {fig['recipe']} at {w}x{h}, {args.spp} spp, {workers} workers "
          f"replaced every {args.scenes_per_worker} scenes ({chosen.variant}): {fig['done']} done, "
          f"{fig['failed']} failed in {fig['wall_seconds'] / 60:.1f} min")
    for f in fig["failures"]:
        print(f"  failed scene {f['index']} ({f['attempts']} attempts): {f['error'][:160]}")
    print(f"  scenes/hour per window of {fig['window_scenes']}: " + " ".join(f"{r:.0f}" for r in fig["scenes_per_hour_windows"]))
    print(f"  steady scenes/hour (windows after the first): median {fig['scenes_per_hour_steady_median']:.0f}, "
          f"spread {fig['scenes_per_hour_steady_spread']:.0f}")
    print("  worker CPU s/scene per window: " + " ".join(f"{c:.2f}" for c in fig["worker_cpu_seconds_per_scene_windows"]))
    for key in ("worker_rss_slope_mb_per_100_scenes_median", "worker_rss_slope_mb_per_100_scenes_max",
                "worker_last_rss_slope_mb_per_generation", "parent_rss_slope_mb_per_100_scenes",
                "worker_rss_late_half_slope_mb_per_100_scenes_median", "worker_rss_mb_median", "worker_rss_mb_max",
                "workers_seen"):
        print(f"  {key:<44} {fig[key] if fig[key] is None else round(fig[key], 2)}")
    print("  fault check: " + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in fig["check"].items()))
    raw = {k: fig.pop(k) for k in ("samples", "scene_times", "started")}
    (ROOT / "bench").mkdir(exist_ok=True)
    (ROOT / "bench" / "longrun-samples.json").write_text(json.dumps(raw) + "\n")   # for a closer look; not committed
    record("longrun", fig, {
        "recipe": fig["recipe"], "resolution": [w, h], "spp": args.spp, "scenes": args.scenes, "workers": workers,
        "scenes_per_worker": args.scenes_per_worker, "rss_sample_seconds": 1.0,
        "faults": f"scene {faults.bad_asset[0]} draws a truncated library asset; scene {faults.physics[0]} has a "
                  "step budget too small to settle",
        "timing": "wall clock of the run; per-window rates from the run log's scene times"}, began)
    if not all(fig["check"].values()):
        sys.exit(1)


if __name__ == "__main__":
    main()
