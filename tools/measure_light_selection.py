"""What render.light_selection buys (render/light_selection.py): a bench view rendered as the pipeline renders it
(16 spp, render.barrier_spp_factor's samples on the bands, guides and OIDN), with Mitsuba's uniform choice of
the light a shadow ray goes to and with datagen's visible-light weights, against the bench's cached stock `path`
reference (tools/bench_clean.py; its own noise subtracted), and the raw images' relative variance from pairs of
renders. Both arms take the same seeds in each repeat (common random numbers: the difference is the weights');
relMSE per region and CPU seconds per render, medians over the interleaved repeats.

    PYTHONPATH=. .venv/bin/python tools/measure_light_selection.py [--scene shelf|barrier] [--repeats 3]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_clean import (CONVERGED_SPPS, barrier_pixels, barrier_scene, denoised_view, shelf_scene,  # noqa: E402
                         view_setup)
from bench_common import EPS, cache_file, cached_reference, rel_mse, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.barrier_samples import render_with_barrier_samples  # noqa: E402
from datagen.render.loop import render_film  # noqa: E402

ARMS = ("uniform", "visible")
SPP = 16


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", choices=("shelf", "barrier"), default="shelf")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    backend.activate(None)
    catalog = load_catalog()
    b = shelf_scene((612, 512), catalog) if args.scene == "shelf" else barrier_scene(256, catalog)
    spp = next((s for s in CONVERGED_SPPS + (4096, 2048, 1024) if cache_file(b.identity(s)).is_file()), None)
    if spp is None:
        sys.exit(f"no cached reference of the {args.scene} view: run tools/bench_clean.py --scene {args.scene} first")
    ref, ref_noise, _ = cached_reference(b.identity(spp), None)
    own = {r: float(ref_noise[m].mean()) for r, m in b.masks.items()}
    print(f"reference: stock path {spp} spp, own relMSE " + " ".join(f"{r} {v:.4f}" for r, v in own.items()))
    specs = {arm: b.spec.model_copy(update={"render": b.spec.render.model_copy(update={"light_selection": arm})})
             for arm in ARMS}
    setups = {}
    for arm in ARMS:
        _, wall, cpu = timed(lambda: setups.setdefault(arm, view_setup(specs[arm], b.plain)))
        print(f"{arm}: scene set up in {cpu:.2f} CPU-s")
    weights = [e.sampling_weight() for e in setups["visible"][0].emitters()]
    print("visible weights (scene.emitters() order): " + " ".join(f"{w:.3f}" for w in np.array(weights) / sum(weights)))
    factor = b.spec.render.barrier_spp_factor
    band = b.masks.get("barrier")
    extra = barrier_pixels(band) if factor > 1 and band is not None else None

    def raw(arm: str, seed: int) -> np.ndarray:
        scene, sensor, wavelengths, _ = setups[arm]
        if extra is None:
            return render_film(scene, sensor, SPP, seed, wavelengths).astype(np.float64)
        return render_with_barrier_samples(scene, sensor, SPP, factor, extra, seed, wavelengths)[0].astype(np.float64)

    def denoised(arm: str, seed: int) -> np.ndarray:
        return denoised_view(setups[arm], SPP, seed, b.spec.render.guide_spp, factor, extra)

    for arm in ARMS:
        denoised(arm, 0)                     # compile before timing
    errors = {arm: [] for arm in ARMS}
    seconds = {arm: [] for arm in ARMS}
    variance = {arm: [] for arm in ARMS}
    for repeat in range(args.repeats):
        for arm in ARMS:
            image, _, cpu = timed(lambda: denoised(arm, 1000 * repeat + 1))
            seconds[arm].append(cpu)
            errors[arm].append({r: rel_mse(image, ref, m) - own[r] for r, m in b.masks.items()})
            pair = [raw(arm, 1000 * repeat + 5 + k) for k in range(2)]
            var = ((pair[0] - pair[1]) ** 2 / 2 / (ref ** 2 + EPS)).mean(axis=-1)
            variance[arm].append({r: var[m].mean() for r, m in b.masks.items()})
            print(f"repeat {repeat} {arm}: " + " ".join(f"{r} {e:.4f}" for r, e in errors[arm][-1].items()), flush=True)
    regions = list(b.masks)
    print(f"\n{args.scene}, {SPP} spp, denoised; {args.repeats} repeats")
    print("| light selection | CPU s a view | " + " | ".join(f"relMSE {r}" for r in regions)
          + " | raw relative variance " + " / ".join(regions) + " |")
    print("|---" * (len(regions) + 3) + "|")
    for arm in ARMS:
        err = " | ".join(f"{np.median([e[r] for e in errors[arm]]):.4f}" for r in regions)
        var = " / ".join(f"{np.median([v[r] for v in variance[arm]]):.4f}" for r in regions)
        print(f"| {arm} | {np.median(seconds[arm]):.1f} | {err} | {var} |")


if __name__ == "__main__":
    main()
