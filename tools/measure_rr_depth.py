"""Russian roulette depth (render.rr_depth) by efficiency, without a reference (part of `make bench`: section
"roulette" of bench/results.json). Roulette is unbiased, so each setting's error is its variance, estimated per
pixel from pairs of independent renders as (A - B)^2 / 2. Efficiency = 1 / (relative variance x CPU seconds of one
render): higher is better at equal noise; reported against the first depth listed. Settings are interleaved per
repeat on the same seeds; the first render of each (kernel compile) is not timed.
Scenes (tools/bench_clean.py's): shelf, the default shelf scene's left view (seed 2026, scene 0); barrier, the
bench's tote of glass under a thin sheet. Both through datagen's render loop with the lamps' wavelengths.
Usage: python tools/measure_rr_depth.py [--scene shelf|barrier|both] [--shelf-resolution 306x256] [--shelf-recipe R]
       [--barrier-size 256] [--spp 16] [--depths 8,5,3,2,1] [--repeats 4] [--denoised-spp 25 --reference-spp 1024]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_clean  # noqa: E402
from bench_common import begin, record, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.load import wavelength_density  # noqa: E402
from datagen.render.loop import render_film  # noqa: E402


def scenes_by_depth(b, depths: list[int]):
    """({depth: the bench scene loaded with roulette from that depth}, the lamps' wavelength density)."""
    scenes = {d: bench_clean.load_plain({**b.plain, "integrator": {**b.plain["integrator"], "rr_depth": d}})
              for d in depths}
    spec = b.spec
    wavelengths = wavelength_density(spec.model_copy(update={"render": spec.render.model_copy(
        update={"wavelengths": "lamps"})}), scenes[depths[0]].sensors()[0])
    return scenes, wavelengths


def interleaved(depths: list[int], repeats: int, one, run) -> dict[int, list]:
    """{depth: [run(depth, repeat) for each repeat]}, the depths interleaved within each repeat, after one(depth, 0)
    for each depth untimed (its kernel compiles)."""
    for d in depths:
        one(d, 0)
    results: dict[int, list] = {d: [] for d in depths}
    for repeat in range(repeats):
        for d in depths:
            results[d].append(run(d, repeat))
    return results


def measure(b, depths: list[int], spp: int, repeats: int) -> dict:
    """{depth: cpu seconds per render, relative variance and efficiency (against depths[0]) per region}."""
    scenes, wavelengths = scenes_by_depth(b, depths)

    def one(depth, seed):
        scene = scenes[depth]
        return render_film(scene, scene.sensors()[0], spp, seed, wavelengths).astype(np.float64)

    def pair(depth, repeat):
        a, _, cpu_a = timed(lambda: one(depth, 10 * repeat + 1))
        c, _, cpu_c = timed(lambda: one(depth, 10 * repeat + 2))
        return a, c, cpu_a, cpu_c

    pairs = interleaved(depths, repeats, one, pair)
    out, base = {}, None
    for d in depths:
        mean = np.mean([x for a, c, *_ in pairs[d] for x in (a, c)], axis=0)
        relvar = np.mean([(a - c) ** 2 / 2 for a, c, *_ in pairs[d]], axis=0) / (mean ** 2 + 0.01)
        cpu = [s for *_, cpu_a, cpu_c in pairs[d] for s in (cpu_a, cpu_c)]
        seconds = float(np.median(cpu))
        regions = {r: float(relvar[m].mean()) for r, m in b.masks.items()}
        efficiency = {r: 1.0 / (v * seconds) for r, v in regions.items()}
        base = base or efficiency
        out[str(d)] = {"cpu_seconds": seconds, "cpu_seconds_min": min(cpu), "cpu_seconds_max": max(cpu),
                       "image_mean": float(mean.mean()), "relvar": regions,
                       "efficiency_vs_first": {r: efficiency[r] / base[r] for r in regions}}
        print(f"{b.name} rr_depth {d}: {seconds:.2f} s ({min(cpu):.2f}-{max(cpu):.2f}), image mean "
              f"{mean.mean():.4f}, " + ", ".join(f"{r} {regions[r]:.4f} (x{efficiency[r] / base[r]:.2f})"
                                                 for r in regions), flush=True)
    return out


def denoised(b, depths: list[int], spp: int, reference_spp: int, repeats: int) -> dict:
    """{depth: denoised relMSE per region at `spp` (median over repeats, the reference's own relMSE subtracted)
    and CPU seconds of colour + guides + OIDN}, against bench_clean.py's stock `path` reference."""
    import mitsuba as mi

    from datagen.render.denoise import denoise
    from datagen.render.guides import render_guides
    from datagen.render.objects import to_objects
    from datagen.render.scene_dict import sensor_dict

    spec = b.spec
    ref, ref_noise = bench_clean.reference(b, bench_clean.load_plain(bench_clean.stock_dict(
        b.plain, spec.render.max_depth)), reference_spp)
    own = {r: float(ref_noise[m].mean()) for r, m in b.masks.items()}
    guide_sensor = mi.load_dict(to_objects(sensor_dict(spec.cameras[0], spec.render.model_copy(
        update={"camera_response": "cie"}))))
    scenes, wavelengths = scenes_by_depth(b, depths)

    def one(depth, seed):
        scene = scenes[depth]
        rgb = render_film(scene, scene.sensors()[0], spp, seed, wavelengths)
        albedo, normal = render_guides(scene, guide_sensor, spec.render.guide_spp, seed)
        return denoise(rgb.astype(np.float32), albedo, normal, spec.render.guide_spp).astype(np.float64)

    def error(depth, repeat):
        image, _, cpu = timed(lambda: one(depth, 100 * repeat + 7))
        return cpu, {r: bench_clean.rel_mse(image, ref, m) - own[r] for r, m in b.masks.items()}

    runs = interleaved(depths, repeats, one, error)
    out = {}
    for d in depths:
        relmse = {r: float(np.median([e[r] for _, e in runs[d]])) for r in b.masks}
        out[str(d)] = {"cpu_seconds": float(np.median([c for c, _ in runs[d]])), "relmse": relmse}
        print(f"{b.name} denoised at {spp} spp, rr_depth {d}: {out[str(d)]['cpu_seconds']:.2f} s, relMSE "
              + ", ".join(f"{r} {v:.4f}" for r, v in relmse.items()), flush=True)
    return {"spp": spp, "reference": f"stock path, {reference_spp} spp", "reference_relmse": own, "depths": out}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", choices=("shelf", "barrier", "both"), default="both")
    ap.add_argument("--shelf-resolution", default="306x256")
    ap.add_argument("--shelf-recipe", type=Path, default=bench_clean.ROOT / "scenes" / "shelf.yaml",
                    help="the shelf scene's recipe (scene 0 of seed 2026)")
    ap.add_argument("--barrier-size", type=int, default=256)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--depths", default="8,5,3,2,1", help="the first is the baseline of the efficiency ratios")
    ap.add_argument("--repeats", type=int, default=4)
    ap.add_argument("--denoised-spp", type=int, default=0,
                    help="also the denoised relMSE at this spp per depth against a stock reference (0: off)")
    ap.add_argument("--reference-spp", type=int, default=1024, help="that reference's spp (cached)")
    args = ap.parse_args()
    began = begin()
    backend.activate(None)
    catalog = load_catalog()
    width, height = (int(v) for v in args.shelf_resolution.split("x"))
    depths = [int(v) for v in args.depths.split(",")]
    figures = {}
    for name in (("shelf", "barrier") if args.scene == "both" else (args.scene,)):
        b = (bench_clean.shelf_scene((width, height), catalog, args.shelf_recipe)
             if name == "shelf" else bench_clean.barrier_scene(args.barrier_size, catalog))
        figures[name] = {"resolution": [b.spec.cameras[0].width, b.spec.cameras[0].height],
                         "depths": measure(b, depths, args.spp, args.repeats)}
        if args.denoised_spp:
            figures[name]["denoised"] = denoised(b, depths, args.denoised_spp, args.reference_spp, args.repeats)
    record("roulette", figures, {
        "scenes": f"shelf: {args.shelf_recipe.name} seed 2026 scene 0, left view; barrier: bench_integrator.py's tote "
                  "under a thin sheet", "spp": args.spp, "pairs per depth": args.repeats, "depths": args.depths,
        "timing": "CPU seconds of the process per render (all renderer threads), median over the pairs' renders; "
                  "variance (A-B)^2/2 per pixel over (mean^2 + 0.01), averaged per region"}, began)


if __name__ == "__main__":
    main()
