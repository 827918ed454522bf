"""Render-mesh interpenetration of settled scenes (physics only, no rendering): per recipe, the deepest overlap of
each scene (datagen/geometry/overlap.py) and its distribution; behind docs/testing.md's figures.
Usage: python tools/measure_overlap.py [--scenes 50] [--seed 0] [--json out.json] scenes/tote.yaml scenes/shelf.yaml ...
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from datagen.assets import load_catalog
from datagen.geometry.overlap import MAX_PENETRATION, render_overlaps
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, settle
from datagen.recipe.models import load_recipe


def settled(recipe, catalog, seed: int, index: int):
    """The scene as the pipeline would render it: rejected layouts are redrawn with the next attempt."""
    for attempt in range(recipe.max_attempts):
        try:
            return settle(sample_scene(recipe, catalog, seed, index, attempt), recipe.physics, catalog)
        except SceneRejected:
            continue
    return None


def measure(path: Path, catalog, scenes: int, seed: int) -> dict:
    recipe = load_recipe(path)
    rows = []
    for index in range(scenes):
        t = time.perf_counter()
        spec = settled(recipe, catalog, seed, index)
        physics = time.perf_counter() - t
        if spec is None:
            rows.append({"index": index, "made": False})
            continue
        t, cpu = time.perf_counter(), time.process_time()      # CPU time too: the machine may be shared
        found = render_overlaps(spec, catalog)
        check, check_cpu = time.perf_counter() - t, time.process_time() - cpu
        worst = found[0] if found else None
        rows.append({"index": index, "made": True, "items": len(spec.items()), "physics_s": physics, "check_s": check,
                     "check_cpu_s": check_cpu,
                     "depth_mm": 1000 * worst.depth if worst else 0.0,
                     "pair": [worst.source, worst.target] if worst else None,
                     "over": [[o.source, o.target, round(1000 * o.depth, 3)] for o in found if o.depth > MAX_PENETRATION]})
        print(f"{recipe.name} {index}: {rows[-1]['depth_mm']:.2f} mm {rows[-1]['pair']} "
              f"({len(spec.items())} items, physics {physics:.1f} s, check {check:.2f} s)", flush=True)
    made = [r for r in rows if r["made"]]
    depth = np.array([r["depth_mm"] for r in made])
    summary = {"recipe": recipe.name, "scenes": len(made), "unmade": len(rows) - len(made),
               "worst_mm": float(depth.max()), "median_mm": float(np.median(depth)),
               "p99_mm": float(np.percentile(depth, 99)), "over_2mm": int((depth > 1000 * MAX_PENETRATION).sum()),
               "check_s_per_scene": float(np.mean([r["check_s"] for r in made])),
               "check_cpu_s_per_scene": float(np.mean([r["check_cpu_s"] for r in made])),
               "physics_s_per_scene": float(np.mean([r["physics_s"] for r in made]))}
    return {"summary": summary, "rows": rows}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("recipes", nargs="+", type=Path)
    ap.add_argument("--scenes", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    catalog = load_catalog()
    results = [measure(path, catalog, args.scenes, args.seed) for path in args.recipes]
    print("recipe      scenes  worst mm  median mm  p99 mm  > 2 mm  check s/scene (CPU s)  physics s/scene")
    for r in results:
        s = r["summary"]
        print(f"{s['recipe']:10s} {s['scenes']:6d} {s['worst_mm']:9.2f} {s['median_mm']:10.2f} {s['p99_mm']:7.2f} "
              f"{s['over_2mm']:7d} {s['check_s_per_scene']:8.2f} ({s['check_cpu_s_per_scene']:.2f}) "
              f"{s['physics_s_per_scene']:16.2f}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
