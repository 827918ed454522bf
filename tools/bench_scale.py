"""`make bench`, scale figures (the scale issue): for the tote recipe at its defaults, seconds per scene and per
megapixel-sample, the share of wall time outside the path tracer, the speed-up from 1 to 2 workers, the kernel
compile share of later scenes in one process, and peak RSS of one worker at 768x768 and at 2448x2048, 64 spp.
Prints figures and merges them into bench/results.json; asserts nothing.

Usage: python tools/bench_scale.py [--scenes 4] [--no-large]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from datagen import backend
from datagen.assets import load_catalog
from datagen.executors import run_local
from datagen.pipeline import Timer, render_spec
from datagen.physics import SceneRejected, settle
from datagen.recipe import load_recipe
from datagen.sampling import sample_scene

ROOT = Path(__file__).resolve().parent.parent
RECIPE = ROOT / "scenes" / "tote.yaml"
RSS_SCRIPT = """
import resource, sys
from pathlib import Path
from datagen import backend
from datagen.assets import load_catalog
from datagen.executors import run_local
from datagen.recipe import load_recipe
backend.activate(None)
w, h = (int(v) for v in sys.argv[2].split("x"))
recipe = load_recipe(sys.argv[1]).with_overrides(spp=64, resolution=(w, h))
run_local(recipe, load_catalog(), 0, [0], Path(sys.argv[3]), {}, progress=False)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def stage_figures(recipe, catalog, scenes: int) -> dict:
    """Per-scene stage seconds in one process after a warm-up scene: the path tracer's share and the rest."""
    with tempfile.TemporaryDirectory() as tmp:
        run_local(recipe, catalog, 999, [0], Path(tmp) / "warm", {}, progress=False)
        t0 = time.perf_counter()
        outcomes = run_local(recipe, catalog, 0, list(range(scenes)), Path(tmp) / "run", {}, progress=False)
        wall = (time.perf_counter() - t0) / scenes
    ok = [o for o in outcomes if o.ok]
    render = sum(o.seconds.get("render", 0.0) for o in ok) / len(ok)
    width, height = recipe.camera.resolution
    return {"seconds_per_scene": wall, "render_seconds_per_scene": render,
            "overhead_fraction": 1 - render / wall,
            "seconds_per_megapixel_sample": render / (width * height * recipe.render.spp / 1e6),
            "stage_seconds": {k: sum(o.seconds.get(k, 0.0) for o in ok) / len(ok)
                              for k in sorted({k for o in ok for k in o.seconds})}}


def jit_figures(recipe, catalog, scenes: int) -> dict:
    """Compile share of each scene rendered in one process: render once, then again with every kernel cached;
    the difference is compilation (and kernel lookup). Scene 0 is the first, the others are 'later'."""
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
        first, again = Timer(), Timer()
        render_spec(spec, catalog, first)
        render_spec(spec, catalog, again)
        shares.append(max(0.0, 1 - again.seconds["render"] / first.seconds["render"]))
    return {"jit_fraction_first_scene": shares[0], "jit_fraction_later_scenes": sum(shares[1:]) / max(len(shares) - 1, 1)}


def speedup(recipe, catalog, scenes: int, variant: str) -> dict:
    times = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            run_local(recipe, catalog, 999, [0], Path(tmp) / "warm", {}, progress=False, workers=workers, variant=variant)
            t0 = time.perf_counter()
            run_local(recipe, catalog, 0, list(range(scenes)), Path(tmp) / "run", {}, progress=False, workers=workers,
                      variant=variant)
            times[workers] = time.perf_counter() - t0
    return {"seconds_1_worker": times[1], "seconds_2_workers": times[2], "speedup_2_workers": times[1] / times[2]}


def peak_rss_gb(resolution: str) -> float:
    """Peak RSS of one worker process rendering one tote scene at `resolution`, 64 spp."""
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([sys.executable, "-c", RSS_SCRIPT, str(RECIPE), resolution, tmp],
                              capture_output=True, text=True, check=True)
    return int(done.stdout.split()[-1]) / 2**20


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=4)
    ap.add_argument("--no-large", action="store_true", help="skip the 2448x2048 peak-RSS render (minutes)")
    args = ap.parse_args()
    chosen = backend.activate(None)
    recipe = load_recipe(RECIPE)
    catalog = load_catalog()
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))
    results = {"variant": chosen.variant, **stage_figures(recipe, catalog, args.scenes),
               **jit_figures(recipe, catalog, 3), **speedup(recipe, catalog, 2 * args.scenes, chosen.variant),
               "peak_rss_gb_768": peak_rss_gb("768x768")}
    if not args.no_large:
        results["peak_rss_gb_2448x2048_64spp"] = peak_rss_gb("2448x2048")
    print(f"scale figures, tote.yaml defaults ({chosen.variant}):")
    for key, value in results.items():
        if key != "stage_seconds":
            print(f"  {key:<32} {value if isinstance(value, str) else f'{value:.4g}'}")
    print("  stages: " + ", ".join(f"{k} {v:.3f} s" for k, v in results["stage_seconds"].items()))
    targets = {"overhead_fraction < 0.10": results["overhead_fraction"] < 0.10,
               "speedup_2_workers >= 1.8": results["speedup_2_workers"] >= 1.8,
               "jit_fraction_later_scenes < 0.05": results["jit_fraction_later_scenes"] < 0.05,
               "peak_rss_gb_2448x2048_64spp < 4": results.get("peak_rss_gb_2448x2048_64spp", 0) < 4}
    print("  targets: " + ", ".join(f"{k}: {'met' if ok else 'MISSED'}" for k, ok in targets.items()))
    out = ROOT / "bench" / "results.json"
    out.parent.mkdir(exist_ok=True)
    merged = json.loads(out.read_text()) if out.is_file() else {}
    merged.update(results)
    out.write_text(json.dumps(merged, indent=1) + "\n")


if __name__ == "__main__":
    main()
