"""Does the paired render (rgb_nobarrier) need render.barrier_spp_factor's extra samples where the bands were?

The bench's shelf view (tools/bench_clean.py: scenes/shelf.yaml, seed 2026, scene 0, left view) without its
bands, denoised: 16 spp everywhere, 16 spp with 4x on the band pixels (rgb's pixels, barrier_mask and its border:
what the pipeline gives rgb_nobarrier), and 25 spp everywhere (about the second's time), against a stock
`path` reference of the same scene without bands (cached, bench_common), less its own noise. relMSE over all
pixels, inside barrier_mask ("band") and outside it; CPU seconds of the process per render (colour, guides, OIDN),
medians over interleaved repeats on new seeds.

    PYTHONPATH=. .venv/bin/python tools/measure_paired_samples.py     # about 6 minutes the first time, 1 after
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_clean import (barrier_pixels, denoised_view, load_plain, render, shelf_scene, stock_dict,  # noqa: E402
                         view_setup)
from bench_common import cached_reference, rel_mse, scene_digest, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.scene_dict import without_barriers  # noqa: E402

ARMS = ("16", "16x4", "25")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--resolution", default="306x256")
    ap.add_argument("--reference-spp", type=int, default=4096)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    backend.activate(None)
    import mitsuba as mi

    width, height = (int(v) for v in args.resolution.split("x"))
    b = shelf_scene((width, height), load_catalog())
    spec = b.spec
    plain = without_barriers(b.plain, spec, only_ignored=True)       # the scene rgb_nobarrier renders
    stock_plain = stock_dict(plain, spec.render.max_depth)
    stock = load_plain(stock_plain)
    identity = f"halves|{scene_digest(stock_plain)}|{args.reference_spp}|{mi.__version__}|{mi.variant()}|nobarrier"
    ref, ref_noise, _ = cached_reference(identity, lambda seed: render(stock, args.reference_spp // 2, seed))
    band = b.masks["barrier"]
    regions = {"all": np.ones_like(band), "band": band, "outside": ~band}
    own = {r: float(ref_noise[m].mean()) for r, m in regions.items()}
    print("reference's own relMSE " + " ".join(f"{r} {v:.4f}" for r, v in own.items()))
    setup = view_setup(spec, plain)
    extra = barrier_pixels(band)
    print(f"band pixels {band.mean():.3f} of the image, {extra.mean():.3f} with the border")

    def denoised(arm: str, seed: int) -> np.ndarray:
        if arm == "16x4":
            return denoised_view(setup, 16, seed, spec.render.guide_spp, 4, extra)
        return denoised_view(setup, int(arm), seed, spec.render.guide_spp)

    for arm in ARMS:
        denoised(arm, 0)                    # compile first
    runs: dict[str, list] = {arm: [] for arm in ARMS}
    for repeat in range(args.repeats):
        for arm in ARMS:
            image, _, cpu = timed(lambda: denoised(arm, 100 + repeat))
            runs[arm].append((cpu, {r: max(rel_mse(image, ref, m) - own[r], 1e-9) for r, m in regions.items()}))
    for arm, rs in runs.items():
        print(f"{arm:5s} {np.median([c for c, _ in rs]):5.2f} CPU-s | relMSE "
              + " ".join(f"{r} {np.median([e[r] for _, e in rs]):.4f}" for r in regions))


if __name__ == "__main__":
    main()
