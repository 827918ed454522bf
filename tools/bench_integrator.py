"""Equal-noise benchmark (part of `make bench`): seconds for stock `path` (Mitsuba's defaults: independent sampler)
and for datagen's defaults (`datagen_path`, multijitter sampler; also with the independent sampler, the
integrator alone) to reach a relative MSE of 0.01 on a fixed scene: a tote of glass and glossy items under a
thin translucent sheet, 768x768.

relMSE = mean over pixels and channels of (X - R)^2 / (R^2 + 0.01); R is a high-spp datagen_path render (both
integrators converge to the same image: tests/test_integrator.py). Each integrator renders a doubling series
of spp; relMSE is interpolated between the two renders around 0.01 (or extrapolated as c / spp) to find the spp (and, with the measured seconds per
spp, the time) at which it reaches 0.01. Results are merged into bench/results.json.
Usage: python tools/bench_integrator.py [--size 768] [--reference-spp 512] [--max-spp 128]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from datagen.assets import load_catalog
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, settle
from datagen.recipe.models import load_recipe, parse_recipe
from datagen.render import backend
from datagen.render.objects import to_objects
from datagen.render.scene_dict import build_scene_dict

ROOT = Path(__file__).resolve().parent.parent
TARGET = 0.01


def benchmark_scene(size: int):
    """tote.yaml scene with glass and glossy items, settled, plus a 1 mm-class thin sheet over the tote rim."""
    import mitsuba as mi

    data = load_recipe(ROOT / "scenes" / "tote.yaml").model_dump(mode="json", exclude={"material_families"})
    data["objects"] = {**data["objects"], "materials": {"transparent": 1, "specular": 1}, "count": 6}
    data["camera"] = {**data["camera"], "resolution": [size, size]}
    recipe = parse_recipe(data, "equal-noise benchmark")
    catalog = load_catalog()
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))
    for attempt in range(recipe.max_attempts):
        try:
            spec = settle(sample_scene(recipe, catalog, 2024, 0, attempt), recipe.physics, catalog)
            break
        except SceneRejected:
            continue
    scene_dict, _ = build_scene_dict(spec, catalog)
    tote = next(o for o in spec.objects if o.role == "container")
    inner = np.asarray(tote.primitive.inner_size)
    scene_dict["barrier_sheet"] = {
        "type": "rectangle", "bsdf": {"type": "thindielectric", "int_ior": 1.49,
                                      "specular_transmittance": {"type": "rgb", "value": [0.92, 0.95, 0.9]}},
        "to_world": mi.ScalarTransform4f(np.asarray(tote.pose).tolist()).translate([0, 0, inner[2] + 0.002])
                    .scale([inner[0] / 2 + 0.02, inner[1] / 2 + 0.02, 1])}
    return scene_dict, spec


def load_with(scene_dict: dict, integrator: str, max_depth: int, sampler: str):
    import mitsuba as mi

    from datagen.render.integrator import register

    register()
    d = dict(scene_dict)
    d["integrator"] = {"type": integrator, "max_depth": max_depth, "rr_depth": 8}
    for key, value in d.items():
        if key.startswith("sensor_") and isinstance(value, dict):
            d[key] = {**value, "sampler": {"type": sampler}}
    return mi.load_dict(to_objects(d), optimize=False)


def render(scene, spp: int, seed: int):
    """(image, seconds, samples per pixel actually taken): multijitter rounds some counts up (128 -> 132)."""
    import mitsuba as mi

    t0 = time.perf_counter()
    image = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]
    return image, time.perf_counter() - t0, int(scene.sensors()[0].sampler().sample_count())


def rel_mse(x: np.ndarray, ref: np.ndarray) -> float:
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + 0.01)))


def series(scene, ref, ref_noise: float, max_spp: int, seed: int):
    """relMSE of a doubling spp series against the reference, less the reference's own estimated relMSE (the
    two errors add), so a finite reference does not flatter the noisier integrator."""
    render(scene, 1, seed)          # compile the kernels before timing
    rows, spp = [], 4
    while spp <= max_spp:
        image, seconds, taken = render(scene, spp, seed + spp)
        # "spp" is what was taken: noise and cost both follow the samples actually rendered
        rows.append({"spp": taken, "requested_spp": spp, "seconds": seconds,
                     "relmse": max(rel_mse(image, ref) - ref_noise, 1e-9)})
        spp *= 2
    return rows


def time_to_target(rows) -> tuple[float, float]:
    """(spp, seconds) at which relMSE reaches TARGET: interpolated in log-log between the two renders around
    it, or extrapolated as c / spp from the last one; seconds from the largest render's seconds per spp."""
    last = rows[-1]
    hit = next((r for r in rows if r["relmse"] <= TARGET), None)
    if hit is not None and hit is not rows[0]:
        prev = rows[rows.index(hit) - 1]
        k = np.log(prev["relmse"] / hit["relmse"]) / np.log(hit["spp"] / prev["spp"])
        spp = prev["spp"] * (prev["relmse"] / TARGET) ** (1 / k)
    elif hit is rows[0]:
        spp = rows[0]["spp"] * rows[0]["relmse"] / TARGET
    else:
        spp = last["spp"] * last["relmse"] / TARGET
    return float(spp), float(spp * rows[-1]["seconds"] / rows[-1]["spp"])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=768)
    ap.add_argument("--reference-spp", type=int, default=512)
    ap.add_argument("--max-spp", type=int, default=128)
    ap.add_argument("--max-depth", type=int, default=16)
    ap.add_argument("--variant", default=None)
    args = ap.parse_args()
    chosen = backend.activate(args.variant)
    scene_dict, _ = benchmark_scene(args.size)
    ours = load_with(scene_dict, "datagen_path", args.max_depth, "multijitter")       # datagen's defaults
    ours_independent = load_with(scene_dict, "datagen_path", args.max_depth, "independent")
    stock = load_with(scene_dict, "path", args.max_depth, "independent")              # Mitsuba's defaults
    half = args.reference_spp // 2
    ref_a, t_a, _ = render(ours, half, 10_000)
    ref_b, t_b, _ = render(ours, half, 20_000)
    ref = (ref_a + ref_b) / 2
    ref_noise = rel_mse(ref_a, ref_b) / 4          # relMSE of the averaged reference against the truth (approx.)
    results = {"variant": chosen.variant, "size": args.size, "reference_spp": args.reference_spp,
               "reference_relmse_estimate": ref_noise}
    for name, scene in (("stock", stock), ("datagen", ours), ("datagen_independent_sampler", ours_independent)):
        rows = series(scene, ref, ref_noise, args.max_spp, 1)
        spp, seconds = time_to_target(rows)
        results[f"series_{name}"] = rows
        results[f"spp_to_relmse_0p01_{name}"] = spp
        results[f"seconds_to_relmse_0p01_{name}"] = seconds
        print(f"{name:8s} " + "  ".join(f"{r['spp']}spp {r['relmse']:.4f} ({r['seconds']:.1f}s)" for r in rows)
              + f"  -> relMSE 0.01 at {spp:.0f} spp, {seconds:.1f} s")
    results["equal_noise_speedup_vs_stock"] = results["seconds_to_relmse_0p01_stock"] / results["seconds_to_relmse_0p01_datagen"]
    results["equal_noise_speedup_integrator_only"] = (results["seconds_to_relmse_0p01_stock"]
                                                      / results["seconds_to_relmse_0p01_datagen_independent_sampler"])
    print(f"variant {chosen.variant}, {args.size}x{args.size}; reference {args.reference_spp} spp "
          f"(its own relMSE ~{ref_noise:.5f}); equal-noise speed-up {results['equal_noise_speedup_vs_stock']:.1f}x "
          f"(integrator alone, independent sampler: {results['equal_noise_speedup_integrator_only']:.1f}x)")
    out = ROOT / "bench" / "results.json"
    out.parent.mkdir(exist_ok=True)
    merged = json.loads(out.read_text()) if out.is_file() else {}
    merged.update({k: v for k, v in results.items()})
    out.write_text(json.dumps(merged, indent=1) + "\n")


if __name__ == "__main__":
    main()
