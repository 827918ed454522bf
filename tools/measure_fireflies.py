"""Which light paths make the fireflies of a default shelf scene (issue 20, item 4): a measurement, not a test.

The scene of tools/bench_clean.py (scenes/shelf.yaml, seed 2026, scene 0, its left view) is rendered with
datagen's integrator in G independent groups of S spp, exposed so that the valid pixels' median luminance is
0.18, once per light source alone (the environment, the
sphere bulb, the ceiling panels: each other emitter removed) and once at max_depth 2 (direct light only). Light
adds linearly and the groups are independent, so each source's per-pixel variance is its share of the noise of
the full image. Per pixel, relative variance = var(mean of the groups) / (mean^2 + 0.01) (bench_clean's relMSE
weight); "fireflies" are the top 1 % of pixels by the full image's relative variance.

Printed: the share of all relative variance the top 1 % hold, each source's share of it (all pixels, top 1 %),
the top 1 %'s split by first-hit material class (the ground-truth material mask), and how much of the bulb's
variance is direct light. Usage: python tools/measure_fireflies.py [--resolution 153x128] [--groups 16 --spp 4]
[--recipe scenes/shelf.yaml]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_clean import shelf_spec  # noqa: E402  (tools/ is not a package)
from bench_common import EPS  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.groundtruth import cast  # noqa: E402
from datagen.render.load import load  # noqa: E402
from datagen.render.objects import to_objects  # noqa: E402
from datagen.render.scene_dict import build_scene_dict  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MATERIAL_NAMES = {0: "background", 1: "diffuse", 2: "specular", 3: "transparent", 4: "soft plastic",
                  5: "hard plastic"}


def emitter_keys(scene: dict) -> dict[str, list[str]]:
    """Scene-dict keys of each light source kind present."""
    kinds = {"environment": [k for k in scene if k == "environment"],
             "bulb": [k for k in scene if k == "light"],
             "panels": [k for k in scene if k.startswith("light_panel_")]}
    return {kind: keys for kind, keys in kinds.items() if keys}


def groups(scene, groups: int, spp: int) -> np.ndarray:
    """(G, H, W, 3) independent renders of sensor 0."""
    import mitsuba as mi

    return np.stack([np.array(mi.render(scene, sensor=0, spp=spp, seed=1000 + g), dtype=np.float64)[..., :3]
                     for g in range(groups)])


def rel_variance(stack: np.ndarray, mean_of: np.ndarray) -> np.ndarray:
    """Per-pixel variance of the groups' mean, relative to (mean^2 + EPS), averaged over channels."""
    var = stack.var(axis=0, ddof=1) / stack.shape[0]
    return (var / (mean_of ** 2 + EPS)).mean(axis=-1)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--recipe", default=str(ROOT / "scenes" / "shelf.yaml"))
    ap.add_argument("--resolution", default="153x128")
    ap.add_argument("--groups", type=int, default=16)
    ap.add_argument("--spp", type=int, default=4)
    args = ap.parse_args()
    width, height = (int(v) for v in args.resolution.split("x"))
    backend.activate(None)
    import mitsuba as mi

    catalog = load_catalog()
    spec = shelf_spec((width, height), catalog, Path(args.recipe))
    truth = cast(load(spec, catalog), spec.cameras[0])
    material, valid = truth.material, truth.depth > 0
    plain, _ = build_scene_dict(spec, catalog)
    sources = emitter_keys(plain)
    all_lights = [k for keys in sources.values() for k in keys]

    def variant(keep: list[str], max_depth: int | None = None):
        d = {k: v for k, v in plain.items() if k not in all_lights or k in keep}
        if max_depth is not None:
            d["integrator"] = {**d["integrator"], "max_depth": max_depth}
        return mi.load_dict(to_objects(d), optimize=False, parallel=False)

    t0 = time.perf_counter()
    full = groups(variant(all_lights), args.groups, args.spp)
    # exposed as a camera would: the valid pixels' median luminance at mid grey (0.18), so scenes lit by lights
    # of different power compare at the brightness they are seen at (relMSE's + 0.01 is not scale-free)
    luma = full.mean(axis=0) @ np.array([0.2126, 0.7152, 0.0722])
    scale = 0.18 / max(float(np.median(luma[valid])), 1e-6)
    full = full * scale
    mean = full.mean(axis=0)
    rv_full = rel_variance(full, mean)
    top = rv_full >= np.quantile(rv_full, 0.99)
    print(f"{args.recipe} scene 0 at {width}x{height}, {args.groups} groups x {args.spp} spp, "
          f"integrator {plain['integrator']['type']}, max_depth {spec.render.max_depth}")
    print(f"exposed x{scale:.3g} (valid median luminance 0.18); mean relative variance {rv_full.mean():.4g}, "
          f"relative standard error {np.sqrt(rv_full.mean()):.3f}; the top 1 % of pixels hold "
          f"{100 * rv_full[top].sum() / rv_full.sum():.0f} % of it")
    per_source = {}
    for kind, keys in sources.items():
        per_source[kind] = rel_variance(scale * groups(variant(keys), args.groups, args.spp), mean)
    total = sum(per_source.values())
    for kind, rv in per_source.items():
        print(f"  {kind:12s} share of variance: all pixels {100 * rv.sum() / total.sum():5.1f} %, "
              f"top 1 % {100 * rv[top].sum() / total[top].sum():5.1f} %")
    print("  top 1 % by first-hit material: " + ", ".join(
        f"{MATERIAL_NAMES.get(int(c), c)} {100 * (rv_full[top & (material == c)].sum() / rv_full[top].sum()):.0f} %"
        for c in np.unique(material[top])))
    for kind, keys in sources.items():
        if kind == "environment":
            continue
        direct = rel_variance(scale * groups(variant(keys, max_depth=2), args.groups, args.spp), mean)
        print(f"  {kind}: direct light alone (max_depth 2) has {100 * direct[top].sum() / per_source[kind][top].sum():.0f} % "
              f"of its top-1 % variance, {100 * direct.sum() / per_source[kind].sum():.0f} % over all pixels")
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
