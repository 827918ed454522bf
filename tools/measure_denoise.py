"""What a shelf view's denoise stage costs and buys: the guide pass at several spp, OIDN's filter qualities, and
guides taken as clean, as noisy, or prefiltered by OIDN first (its filter on the albedo and on the normal, then
`cleanAux`, OIDN's advice for noisy guides in final frames).

The bench's shelf view (tools/bench_clean.py: scenes/shelf.yaml, seed 2026, scene 0, left view), its colour as the
recipe renders it (16 spp, render.barrier_spp_factor x that on the bands) on each seed, against the cached stock
`path` reference (`make bench-reference`), less the reference's own noise. CPU seconds of the process per call
(all threads), the guide pass timed twice per spp after a warm-up that compiles its kernels.

    PYTHONPATH=. .venv/bin/python tools/measure_denoise.py          # about 2 minutes, figures in docs/rendering.md
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_clean import (barrier_pixels, load_plain, reference, render_with_barrier_samples,  # noqa: E402
                         shelf_scene, stock_dict, view_setup)
from bench_common import rel_mse, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.denoise import PAD  # noqa: E402
from datagen.render.guides import render_guides  # noqa: E402

GUIDE_SPPS = (36, 16, 8, 4)
# (guide spp, how OIDN takes them)
CASES = ((36, "clean"), (16, "clean"), (36, "prefiltered"), (8, "prefiltered"), (16, "noisy"), (8, "noisy"),
         (4, "noisy"))


def padded(image: np.ndarray) -> np.ndarray:
    mirrored = np.pad(image, ((PAD, PAD), (PAD, PAD), (0, 0)), mode="reflect")
    return np.ascontiguousarray(mirrored, dtype=np.float32)


def prefilter(device, image: np.ndarray, slot: str, quality: int) -> np.ndarray:
    """OIDN's filter on one guide alone (`slot`: albedo or normal), as its documentation prefilters them."""
    import pyoidn

    out = np.empty_like(image)
    flt = pyoidn.Filter(device, "RT")
    flt.set_image(slot, image, pyoidn.OIDN_FORMAT_FLOAT3)
    flt.set_image("output", out, pyoidn.OIDN_FORMAT_FLOAT3)
    flt.set_quality(quality)
    flt.commit()
    flt.execute()
    flt.release()
    return out


def main() -> None:
    import pyoidn

    ap = argparse.ArgumentParser()
    ap.add_argument("--resolution", default="612x512")
    ap.add_argument("--reference-spp", type=int, default=8192, help="a cached reference (make bench-reference)")
    ap.add_argument("--seeds", type=int, default=2)
    args = ap.parse_args()
    backend.activate(None)
    width, height = (int(v) for v in args.resolution.split("x"))
    b = shelf_scene((width, height), load_catalog())
    spec = b.spec
    ref, ref_noise = reference(b, load_plain(stock_dict(b.plain, spec.render.max_depth)), args.reference_spp)
    own = {region: float(ref_noise[m].mean()) for region, m in b.masks.items()}
    scene, sensor, wavelengths, guide_sensor = view_setup(spec, b.plain)
    bands = barrier_pixels(b.masks["barrier"])
    band = b.masks["barrier"]
    factor = spec.render.barrier_spp_factor

    def errors(image) -> str:
        return " ".join(f"{r} {max(rel_mse(image.astype(np.float64), ref, b.masks[r]) - own[r], 1e-9):.4f}"
                        for r in ("all", "barrier", "transparent") if r in b.masks)

    render_with_barrier_samples(scene, sensor, 16, factor, bands, 0, wavelengths)      # compile first
    for spp in GUIDE_SPPS:
        render_guides(scene, guide_sensor, spp, 0)
    colours = []
    for seed in range(args.seeds):
        (rgb, _), _, cpu = timed(lambda: render_with_barrier_samples(scene, sensor, 16, factor, bands, 11 + seed,
                                                                     wavelengths))
        print(f"colour 16 spp, x{factor} on the bands, seed {11 + seed}: {cpu:.1f} CPU-s", flush=True)
        colours.append(rgb)
    guides = {}
    for spp in GUIDE_SPPS:
        cpus = []
        for repeat in range(2):
            guides[spp], _, cpu = timed(lambda: render_guides(scene, guide_sensor, spp, 5 + repeat))
            cpus.append(cpu)
        print(f"guide pass {spp:2d} spp: {' / '.join(f'{c:.2f}' for c in cpus)} CPU-s", flush=True)
    device = pyoidn.Device()
    device.commit()
    qualities = {"high": pyoidn.OIDN_QUALITY_HIGH, "balanced": pyoidn.OIDN_QUALITY_BALANCED}
    for quality, code in qualities.items():
        def denoised(rgb, albedo, normal, how):
            albedo, normal = padded(albedo), padded(normal)
            if how == "prefiltered":
                albedo, normal = prefilter(device, albedo, "albedo", code), prefilter(device, normal, "normal", code)
            clean = pyoidn.denoise(padded(rgb), albedo, normal, hdr=True, quality=quality, clean_aux=how != "noisy")
            return np.maximum(clean[PAD:PAD + rgb.shape[0], PAD:PAD + rgb.shape[1]], 0.0)

        denoised(colours[0], *guides[36], "clean")        # the filter's first run allocates
        for spp, how in CASES:
            runs = [timed(lambda: denoised(rgb, *guides[spp], how)) for rgb in colours]
            cpu = np.mean([c for _, _, c in runs])
            # what the filter itself takes away behind the bands: its output's mean over its input's (no reference)
            kept = np.mean([image[band].mean() / rgb[band].mean() for (image, _, _), rgb in zip(runs, colours)])
            print(f"OIDN {quality:8s} guides {spp:2d} spp {how:11s} {cpu:5.2f} CPU-s | "
                  + " || ".join(errors(image) for image, _, _ in runs) + f" | barrier mean kept {kept:.4f}",
                  flush=True)


if __name__ == "__main__":
    main()
