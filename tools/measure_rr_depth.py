"""Russian roulette depth (render.rr_depth) by efficiency, without a reference: Russian roulette is unbiased, so
each setting's error is its variance, estimated per pixel from pairs of independent renders as (A - B)^2 / 2.
Efficiency = 1 / (relative variance x CPU seconds of one render): higher is better at equal noise. Settings are
interleaved per repeat; the first render of each (kernel compile) is not timed.
Scenes (tools/bench_clean.py's): shelf, the default shelf scene's left view (seed 2026, scene 0); barrier, the
bench's tote under a thin sheet. Both through datagen's render loop with the lamps' wavelengths, as rendered.
Usage: python tools/measure_rr_depth.py [--scene shelf|barrier] [--resolution 306x256] [--spp 16]
       [--depths 8,5,3,2,1] [--repeats 4]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_clean  # noqa: E402
from bench_common import timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.load import wavelength_density  # noqa: E402
from datagen.render.loop import render_film  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", choices=("shelf", "barrier"), default="shelf")
    ap.add_argument("--resolution", default="306x256", help="shelf: WxH; barrier: W is its size")
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--depths", default="8,5,3,2,1")
    ap.add_argument("--repeats", type=int, default=4)
    args = ap.parse_args()
    backend.activate(None)
    catalog = load_catalog()
    width, height = (int(v) for v in args.resolution.split("x"))
    b = (bench_clean.shelf_scene((width, height), 16, catalog) if args.scene == "shelf"
         else bench_clean.barrier_scene(width, 16, catalog))
    depths = [int(v) for v in args.depths.split(",")]
    scenes = {d: bench_clean.load_plain({**b.plain, "integrator": {**b.plain["integrator"], "rr_depth": d}})
              for d in depths}
    spec = b.spec
    wavelengths = wavelength_density(spec.model_copy(update={"render": spec.render.model_copy(
        update={"wavelengths": "lamps"})}), scenes[depths[0]].sensors()[0])

    def one(depth, seed):
        scene = scenes[depth]
        return render_film(scene, scene.sensors()[0], args.spp, seed, wavelengths).astype(np.float64)

    for d in depths:
        one(d, 0)                                    # compile before timing
    pairs: dict[int, list] = {d: [] for d in depths}
    for repeat in range(args.repeats):
        for d in depths:
            a, _, cpu_a = timed(lambda: one(d, 10 * repeat + 1))
            c, _, cpu_c = timed(lambda: one(d, 10 * repeat + 2))
            pairs[d].append((a, c, (cpu_a + cpu_c) / 2))
    print(f"{args.scene} {width}x{height}, {args.spp} spp, {args.repeats} pairs per setting; relative variance "
          f"(A-B)^2/2 / (mean^2 + 0.01) per region, CPU s per render (median), efficiency 1/(relvar x s)")
    base = None
    for d in depths:
        mean = np.mean([x for a, c, _ in pairs[d] for x in (a, c)], axis=0)
        relvar = np.mean([(a - c) ** 2 / 2 for a, c, _ in pairs[d]], axis=0) / (mean ** 2 + 0.01)
        cpu = float(np.median([s for _, _, s in pairs[d]]))
        regions = {r: float(relvar[m].mean()) for r, m in b.masks.items()}
        efficiency = {r: 1.0 / (v * cpu) for r, v in regions.items()}
        base = base or efficiency
        print(f"rr_depth {d}: {cpu:.2f} s, image mean {mean.mean():.4f}, " + ", ".join(
            f"{r} {regions[r]:.4f} (eff x{efficiency[r] / base[r]:.2f})" for r in regions))


if __name__ == "__main__":
    main()
