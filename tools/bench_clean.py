"""Clean images per CPU-second (part of `make bench`): one default shelf scene (scenes/shelf.yaml, its left view)
rendered four ways, each against a reference from stock `path` (never the integrator under test):

  stock     Mitsuba's `path`, independent sampler, mi.render
  raw       datagen's default integrator (render.integrator auto) and sampler (multijitter), mi.render
  adaptive  raw + adaptive sampling (render/adaptive.py): base spp 4, a series of target errors
  denoised  raw + the guide pass + OIDN (render/denoise.py), the default path; times include guides and denoise
  clamp     raw + render.clamp (biased, opt-in): its darkening against the reference is reported

relMSE = mean of (X - R)^2 / (R^2 + 0.01) over a region's pixels and channels, less the reference's own relMSE
(estimated per pixel from its two independent halves), per region: all pixels, `barrier_mask`, transparent items
(material class 3), depth edges (a depth step over 2 % to a neighbour). Every timed render is repeated
(--repeats, default 3) with the arms interleaved; the median CPU seconds (process time, all renderer threads:
less moved by other jobs on a shared machine than wall time) is used and the spread reported, wall seconds
beside it. Seconds to
relMSE 0.01 and 0.002 are interpolated in log-log between the series' points (extrapolated as relMSE ~ 1/time
beyond them, marked "extrapolated").

The reference is cached under .cache/bench-references/ by a hash of the scene spec, the reference spp, Mitsuba's
version and datagen's render/ sources: it is rendered again only when one of them changes.
Usage: python tools/bench_clean.py [--resolution 612x512] [--reference-spp 1024] [--quick]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import begin, cached_reference, code_digest, record, seconds_to, timed  # noqa: E402

from datagen.assets import load_catalog
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, settle
from datagen.recipe.models import load_recipe
from datagen.render import backend
from datagen.render.adaptive import render_adaptive
from datagen.render.denoise import denoise
from datagen.render.groundtruth import cast
from datagen.render.guides import render_guides
from datagen.render.load import load
from datagen.render.objects import to_objects
from datagen.render.scene_dict import build_scene_dict, sensor_dict

ROOT = Path(__file__).resolve().parent.parent
TARGETS = (0.01, 0.002)
EPS = 1e-2


def shelf_spec(resolution: tuple[int, int], catalog, recipe_path: Path = ROOT / "scenes" / "shelf.yaml"):
    """Scene 0 of seed 2026 of a recipe (the default shelf), settled: the bench's scene."""
    recipe = load_recipe(recipe_path).with_overrides(resolution=resolution)
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))
    for attempt in range(recipe.max_attempts):
        try:
            return settle(sample_scene(recipe, catalog, 2026, 0, attempt), recipe.physics, catalog)
        except SceneRejected:
            continue
    raise SystemExit(f"no scene of {recipe_path} settled")


def stock_scene(spec, catalog):
    """The same scene with stock `path` and the independent sampler on every sensor."""
    import mitsuba as mi

    scene, _ = build_scene_dict(spec, catalog)
    scene["integrator"] = {"type": "path", "max_depth": spec.render.max_depth, "rr_depth": 8}
    for key, value in scene.items():
        if key.startswith("sensor_") and isinstance(value, dict):
            scene[key] = {**value, "sampler": {"type": "independent"}}
    return mi.load_dict(to_objects(scene), optimize=False, parallel=False)


def render(scene, spp: int, seed: int) -> np.ndarray:
    import mitsuba as mi

    return np.array(mi.render(scene, sensor=0, spp=spp, seed=seed), dtype=np.float64)[..., :3]


def reference(spec, catalog, spp: int) -> tuple[np.ndarray, np.ndarray]:
    """(reference image, its own relMSE per pixel from its two independent halves), rendered by stock `path` and
    cached by scene, spp, Mitsuba and render code (bench_common.cached_reference)."""
    import mitsuba as mi

    identity = f"halves|{spec.to_json()}|{spp}|{mi.__version__}|{mi.variant()}|{code_digest()}"
    scene = None

    def half(seed: int) -> np.ndarray:
        nonlocal scene
        if scene is None:
            scene = stock_scene(spec, catalog)
        return render(scene, spp // 2, seed)

    t0 = time.perf_counter()
    image, noise, was_cached = cached_reference(identity, half)
    print("reference: cached" if was_cached else f"reference: stock path, {spp} spp in {time.perf_counter() - t0:.0f} s")
    return image, noise


def rel_mse(x: np.ndarray, ref: np.ndarray, mask: np.ndarray | None = None) -> float:
    err = (x - ref) ** 2 / (ref ** 2 + EPS)
    return float(err[mask].mean() if mask is not None else err.mean())


def regions(gt) -> dict[str, np.ndarray]:
    depth = gt.depth
    edges = np.zeros_like(depth, dtype=bool)
    for axis in (0, 1):
        nearer = np.maximum(depth.take(range(1, depth.shape[axis]), axis), 1e-3)
        step = np.abs(np.diff(depth, axis=axis)) > 0.02 * nearer
        pad = [(0, 0), (0, 0)]
        pad[axis] = (0, 1)
        edges |= np.pad(step, pad)
    out = {"all": np.ones_like(depth, dtype=bool), "depth_edges": edges, "transparent": gt.material == 3}
    if gt.barrier_mask is not None:
        out["barrier"] = gt.barrier_mask > 0
    return {k: v for k, v in out.items() if v.sum() >= 50}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--resolution", default="612x512")
    ap.add_argument("--reference-spp", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="306x256, 512-spp reference")
    ap.add_argument("--variant", default=None)
    args = ap.parse_args()
    began = begin()
    if args.quick:
        args.resolution, args.reference_spp = "306x256", 512
    width, height = (int(v) for v in args.resolution.split("x"))
    chosen = backend.activate(args.variant)
    catalog = load_catalog()
    spec = shelf_spec((width, height), catalog)
    ref, ref_noise = reference(spec, catalog, args.reference_spp)
    loaded = load(spec, catalog)
    masks = regions(cast(loaded, spec.cameras[0]))
    stock = stock_scene(spec, catalog)
    ours = loaded.scene
    clamped_spec = spec.model_copy(update={"render": spec.render.model_copy(update={"clamp": 8.0})})
    clamped = load(clamped_spec, catalog).scene
    import mitsuba as mi

    guide_sensor = mi.load_dict(to_objects(sensor_dict(spec.cameras[0], spec.render.model_copy(
        update={"camera_response": "cie"}))))
    render(stock, 1, 0), render(ours, 1, 0), render(clamped, 1, 0)            # compile before timing
    render_adaptive(ours, ours.sensors()[0], 4, 0.05, 8, 0)
    render_guides(ours, guide_sensor, spec.render.guide_spp, 0)

    def denoised(spp, seed):
        rgb = render(ours, spp, seed)
        albedo, normal = render_guides(ours, guide_sensor, spec.render.guide_spp, seed)
        return denoise(rgb.astype(np.float32), albedo, normal).astype(np.float64)

    arms = {
        "stock": [(s, lambda s=s: render(stock, s, 100 + s)) for s in (9, 16, 36, 64)],
        "raw": [(s, lambda s=s: render(ours, s, 200 + s)) for s in (9, 16, 36, 64)],
        "adaptive": [(t, lambda t=t: render_adaptive(ours, ours.sensors()[0], 9, t, 144, 300).rgb)
                     for t in (0.04, 0.02, 0.01)],
        "denoised": [(s, lambda s=s: denoised(s, 400 + s)) for s in (9, 16, 25, 36)],
        "clamp": [(s, lambda s=s: render(clamped, s, 500 + s)) for s in (16, 64)],
    }
    times: dict[tuple[str, object], list[float]] = {}
    walls: dict[tuple[str, object], list[float]] = {}
    images: dict[tuple[str, object], np.ndarray] = {}
    for repeat in range(args.repeats):              # interleaved: every arm once per repeat
        for name, series in arms.items():
            for setting, fn in series:
                image, wall, seconds = timed(fn)
                times.setdefault((name, setting), []).append(seconds)
                walls.setdefault((name, setting), []).append(wall)
                images.setdefault((name, setting), image)
    results = {"clean_variant": chosen.variant, "clean_resolution": [width, height],
               "clean_reference": f"stock path, independent sampler, {args.reference_spp} spp",
               "clean_reference_relmse": {r: float(ref_noise[m].mean()) for r, m in masks.items()},
               "clean_repeats": args.repeats}
    table = []
    for name, series in arms.items():
        points = {region: [] for region in masks}
        for setting, _ in series:
            seconds = float(np.median(times[(name, setting)]))
            spread = float(np.ptp(times[(name, setting)]))
            errs = {region: max(rel_mse(images[(name, setting)], ref, m) - float(ref_noise[m].mean()), 1e-9)
                    for region, m in masks.items()}
            for region in masks:
                points[region].append((seconds, errs[region]))
            table.append(f"{name:9s} {str(setting):>6s} {seconds:7.1f} cpu-s (spread {spread:4.1f}) " +
                         " ".join(f"{r} {e:.4f}" for r, e in errs.items()))
            results[f"clean_{name}_{setting}"] = {"seconds": seconds, "spread": spread, "relmse": errs,
                                                  "wall_seconds": float(np.median(walls[(name, setting)]))}
        for target in TARGETS:
            seconds, extrapolated = seconds_to(points["all"], target)
            key = f"seconds_to_relmse_{str(target).replace('.', 'p')}_{name}"
            results[key] = seconds
            results[key + "_extrapolated"] = extrapolated
    results["clean_speedup_vs_stock"] = (results["seconds_to_relmse_0p002_stock"]
                                         / results["seconds_to_relmse_0p002_denoised"])
    if "barrier" in masks:
        results["barrier_relmse_denoised"] = results["clean_denoised_36"]["relmse"]["barrier"]
    clamp_image = images[("clamp", 64)]
    results["clamp_darkening"] = float(clamp_image.mean() / ref.mean() - 1)
    barrier = masks.get("barrier")
    results["clamp_darkening_barrier"] = (None if barrier is None
                                          else float(clamp_image[barrier].mean() / ref[barrier].mean() - 1))
    print("\n".join(table))
    for target in TARGETS:
        tag = str(target).replace(".", "p")
        shown = []
        for n in arms:
            key = f"seconds_to_relmse_{tag}_{n}"
            shown.append(f"{n} {results[key]:.0f}{'*' if results[key + '_extrapolated'] else ''}")
        print(f"seconds to relMSE {target}: " + ", ".join(shown))
    print(f"clean speed-up vs stock at relMSE 0.002: {results['clean_speedup_vs_stock']:.1f}x; clamp 8.0 darkens "
          f"the image {100 * results['clamp_darkening']:.1f} % (* extrapolated)")
    record("clean", results, {
        "scene": "scenes/shelf.yaml (seed 2026, scene 0), left view", "resolution": [width, height],
        "reference": f"stock path, independent sampler, {args.reference_spp} spp", "repeats": args.repeats,
        "quick": args.quick, "timing": "CPU seconds of the process per render (all renderer threads); "
                                       "medians over interleaved repeats"}, began)

if __name__ == "__main__":
    main()
