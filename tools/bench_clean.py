"""Clean images per CPU-second (part of `make bench`): two scenes, each rendered four ways (and clamped), each
against a reference from stock `path` (never the integrator under test):

  barrier   `make bench`'s barrier scene (tools/bench_integrator.py's benchmark_scene): a tote of glass and glossy
            items under a thin tinted sheet over its rim; results.json section "clean_barrier"
  shelf     one default shelf scene (scenes/shelf.yaml, seed 2026, scene 0), its left view; section "clean"

Arms, per scene:
  stock     Mitsuba's `path`, independent sampler, mi.render
  raw       datagen's default integrator (render.integrator auto: datagen_path where the scene has a thin sheet)
            and the recipe's sampler, mi.render (wavelengths from the film's density)
  lamps     raw through datagen's render loop with wavelengths drawn from the lamps (render/wavelengths.py;
            the same as raw where the scene has no lamp with a spectrum)
  adaptive  lamps + adaptive sampling (render/adaptive.py): base spp 9, a series of target errors
  denoised  lamps + the guide pass + OIDN (render/denoise.py), the default path; times include guides and denoise
  clamp     raw + render.clamp (biased, opt-in): its darkening against the reference is reported

relMSE = mean of (X - R)^2 / (R^2 + 0.01) over a region's pixels and channels, less the reference's own relMSE
(estimated per pixel from its two independent halves), per region: all pixels, `barrier_mask` (the barrier scene:
pixels whose first surface is the sheet), transparent items (material class 3), depth edges (a depth step over 2 %
to a neighbour). Every timed render is repeated (--repeats, default 3) on new seeds with the arms interleaved;
per repeat, each arm's CPU seconds (process time, all renderer threads: less moved by other jobs on a shared
machine than wall time) to relMSE 0.01 and 0.002 are interpolated in log-log between its series' points
(extrapolated as relMSE ~ 1/time beyond them, marked "extrapolated"); the figures are medians over repeats with
their range, wall seconds beside them. Gains per stage are ratios of those medians: integrator = stock / raw,
wavelengths = raw / lamps, adaptive = lamps / adaptive, denoise = lamps / denoised, clean = stock / denoised
(`clean_speedup_vs_stock`).

References are cached under .cache/bench-references/ by a hash of what stock `path` renders (the scene dict, the
files it names, datagen's BSDF plugins: bench_common.scene_digest), the reference spp and Mitsuba's version and
variant: rendered again only when one of them changes, not when the code under test does. The barrier scene's is
the one bench_integrator.py caches (the same identity) when size and spp agree.
Without --reference-spp the most converged reference cached for the scene is used (`make bench-reference` renders
8192 spp ones once: about 45 min for the shelf at 612x512 on 2 cores), else 1024 spp (shelf) / 4096 (barrier).
Usage: python tools/bench_clean.py [--scene barrier|shelf|both] [--barrier-size 256] [--barrier-reference-spp N]
       [--resolution 612x512] [--reference-spp N] [--repeats 3] [--quick] [--reference-only] [--previews DIR]
"""
from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import (begin, cached_reference, is_cached, record, rel_mse, scene_digest, seconds_to,  # noqa: E402
                          spread, timed)
from bench_integrator import SHEET, benchmark_scene, reference_identity  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.layouts.scene import sample_scene  # noqa: E402
from datagen.physics.settle import SceneRejected, settle  # noqa: E402
from datagen.recipe.models import load_recipe  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.adaptive import render_adaptive  # noqa: E402
from datagen.render.barrier_samples import barrier_pixels, render_with_barrier_samples  # noqa: E402
from datagen.render.denoise import denoise  # noqa: E402
from datagen.render.groundtruth import cast, intersect  # noqa: E402
from datagen.render.guides import render_guides  # noqa: E402
from datagen.render.load import load, select_lights, wavelength_density  # noqa: E402
from datagen.render.loop import render_film  # noqa: E402
from datagen.render.objects import to_objects  # noqa: E402
from datagen.render.scene_dict import build_scene_dict, integrator_dict, sensor_dict, without_barriers  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TARGETS = (0.01, 0.002)
CLAMP = 8.0
CONVERGED_SPPS = (65536, 32768, 16384, 8192)    # references `make bench-reference` renders, most converged first
ARM_NAMES = ("stock", "raw", "lamps", "adaptive", "denoised", "bands", "clamp")
# Each arm's series per scene: spp (adaptive: target errors). Unbiased arms (stock, raw, clamp) fall as 1 / time,
# so two points place them; the denoised arm falls slower (the barrier scene: about time^-0.4 from 64 to 144 spp),
# so its series runs out to where it meets relMSE 0.002 rather than extrapolating to it. The shelf at 612x512 costs
# 16x the barrier scene's pixels' time per sample: its series are cut to what places each arm (make bench near 30 min).
SERIES = {
    "barrier": {"stock": (9, 16, 36, 64), "raw": (9, 16, 36, 64), "lamps": (9, 16, 36, 64), "adaptive": (0.04, 0.02),
                "adaptive_max_spp": 144,
                "denoised": (9, 16, 36, 64, 144), "clamp": (16, 64)},
    # the shelf's adaptive arm spends at most the raw arm's 36 spp per pixel: out to 144 it took 251 CPU-s a render
    # (a third of the bench's time) for relMSE 0.64, and it loses on both scenes
    "shelf": {"stock": (9, 36), "raw": (9, 36), "lamps": (9, 36), "adaptive": (0.02,), "adaptive_max_spp": 36,
              "denoised": (9, 16, 36, 64), "bands": (9, 16, 36), "clamp": (36,)},
}
STAGES = {"integrator": ("stock", "raw"), "wavelengths": ("raw", "lamps"), "adaptive": ("lamps", "adaptive"),
          "denoise": ("lamps", "denoised"), "clean": ("stock", "denoised"),
          "bands": ("denoised", "bands"), "clean_default": ("stock", "bands")}   # the last two: scenes whose
# recipe sets render.barrier_spp_factor (the shelf)


@dataclass
class BenchScene:
    name: str               # "barrier" or "shelf"
    section: str            # its section of bench/results.json
    describe: str
    spec: object            # SceneSpec: camera 0 and render settings
    plain: dict             # the scene dict, datagen's integrator as render.integrator picks it
    masks: dict             # region -> H x W bool
    identity: Callable[[int], str]   # its reference's cache identity at a reference spp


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


def regions(gt, barrier: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """The regions relMSE is reported on (those of 50 pixels or more); `barrier` overrides gt.barrier_mask."""
    depth = gt.depth
    edges = np.zeros_like(depth, dtype=bool)
    for axis in (0, 1):
        nearer = np.maximum(depth.take(range(1, depth.shape[axis]), axis), 1e-3)
        step = np.abs(np.diff(depth, axis=axis)) > 0.02 * nearer
        pad = [(0, 0), (0, 0)]
        pad[axis] = (0, 1)
        edges |= np.pad(step, pad)
    out = {"all": np.ones_like(depth, dtype=bool), "depth_edges": edges, "transparent": gt.material == 3}
    if barrier is not None:
        out["barrier"] = barrier
    elif gt.barrier_mask is not None:
        out["barrier"] = gt.barrier_mask > 0
    return {k: v for k, v in out.items() if v.sum() >= 50}


def load_plain(plain: dict):
    import mitsuba as mi

    return mi.load_dict(to_objects(plain), optimize=False, parallel=False)


def stock_dict(plain: dict, max_depth: int) -> dict:
    """The same scene with stock `path` and the independent sampler on every sensor; Russian roulette from the
    depth datagen's integrator uses (render.rr_depth), so the integrator's gain is its own (measure_rr_depth.py
    measures the roulette's)."""
    scene = {**plain, "integrator": {"type": "path", "max_depth": max_depth,
                                     "rr_depth": plain["integrator"]["rr_depth"]}}
    for key, value in scene.items():
        if key.startswith("sensor_") and isinstance(value, dict):
            scene[key] = {**value, "sampler": {"type": "independent"}}
    return scene


def with_clamp(plain: dict, spec, clamp: float) -> dict:
    """datagen's integrator with render.clamp set, as a recipe setting it would get."""
    clamped = spec.model_copy(update={"render": spec.render.model_copy(update={"clamp": clamp})})
    return {**plain, "integrator": integrator_dict(clamped, plain)}


def render(scene, spp: int, seed: int) -> np.ndarray:
    import mitsuba as mi

    return np.array(mi.render(scene, sensor=0, spp=spp, seed=seed), dtype=np.float64)[..., :3]


def shelf_scene(resolution: tuple[int, int], catalog,
                recipe_path: Path = ROOT / "scenes" / "shelf.yaml") -> BenchScene:
    import mitsuba as mi

    spec = shelf_spec(resolution, catalog, recipe_path)
    plain, _ = build_scene_dict(spec, catalog)
    masks = regions(cast(load(spec, catalog), spec.cameras[0]))
    digest = scene_digest(stock_dict(plain, spec.render.max_depth))

    def identity(reference_spp: int) -> str:
        return f"halves|{digest}|{reference_spp}|{mi.__version__}|{mi.variant()}"

    return BenchScene("shelf", "clean", "scenes/shelf.yaml (seed 2026, scene 0), left view", spec, plain, masks,
                      identity)


def barrier_scene(size: int, catalog) -> BenchScene:
    """bench_integrator's tote under a thin sheet; its barrier region is where camera rays meet the sheet first
    (the sheet is not in the spec, so cast() cannot mark it), the other regions from cast() of the spec's scene."""
    from datagen.geometry.cameras import pixel_rays

    plain, spec = benchmark_scene(size, catalog)
    plain = {**plain, "integrator": integrator_dict(spec, plain)}     # auto: datagen_path, the sheet is thin
    camera = spec.cameras[0]
    scene = load_plain(plain)
    origin, directions = pixel_rays(np.asarray(camera.K), np.asarray(camera.world_to_camera), camera.width,
                                    camera.height)
    hits = intersect(scene, origin, directions)
    sheet = next(k for k, s in enumerate(scene.shapes()) if s.id() == SHEET)
    barrier = (hits.shape == sheet).reshape(camera.height, camera.width)
    masks = regions(cast(load(spec, catalog), camera), barrier)
    return BenchScene("barrier", "clean_barrier", "tools/bench_integrator.py's benchmark scene: tote.yaml, 6 glass "
                      "and glossy items (seed 2024, scene 0), a thin tinted sheet over the rim", spec, plain, masks,
                      lambda spp: reference_identity(plain, spec.render.max_depth, spec.render.rr_depth, spp))


def view_setup(spec, plain: dict):
    """(scene, its sensor 0, the lamps' wavelength density or None, the guide pass's hdrfilm sensor) of a bench
    view, as the pipeline renders it denoised."""
    import mitsuba as mi

    scene = load_plain(plain)
    # the lamps' weights as load() sets them: from the scene less its bands, through the bench's view
    truth = (load_plain(without_barriers(plain, spec, only_ignored=True)) if any(b.ignored for b in spec.barriers)
             else scene)
    select_lights(spec.model_copy(update={"cameras": spec.cameras[:1]}), [scene], truth)
    sensor = scene.sensors()[0]
    lamps = spec.model_copy(update={"render": spec.render.model_copy(update={"wavelengths": "lamps"})})
    guide_sensor = mi.load_dict(to_objects(sensor_dict(spec.cameras[0], spec.render.model_copy(
        update={"camera_response": "cie"}))))
    return scene, sensor, wavelength_density(lamps, sensor), guide_sensor


def denoised_view(setup: tuple, spp: int, seed: int, guide_spp: int, factor: int = 1,
                  band_pixels: np.ndarray | None = None) -> np.ndarray:
    """A view_setup view as the pipeline renders it denoised: the colour at `spp` (`factor` x that on
    `band_pixels` where given), the guides at `guide_spp`, then OIDN; float64."""
    scene, sensor, wavelengths, guide_sensor = setup
    if factor > 1 and band_pixels is not None:
        rgb, _ = render_with_barrier_samples(scene, sensor, spp, factor, band_pixels, seed, wavelengths)
    else:
        rgb = render_film(scene, sensor, spp, seed, wavelengths)
    albedo, normal = render_guides(scene, guide_sensor, guide_spp, seed)
    return denoise(np.asarray(rgb, dtype=np.float32), albedo, normal, guide_spp).astype(np.float64)


def reference(bench: BenchScene, stock, spp: int) -> tuple[np.ndarray, np.ndarray]:
    """(reference image, its own relMSE per pixel from its two independent halves), rendered by stock `path` and
    cached (bench_common.cached_reference)."""
    t0 = time.perf_counter()
    image, noise, was_cached = cached_reference(bench.identity(spp), lambda seed: render(stock, spp // 2, seed))
    print(f"{bench.name} reference: " + ("cached" if was_cached else
                                         f"stock path, {spp} spp in {time.perf_counter() - t0:.0f} s"))
    return image, noise


def write_previews(folder: Path, name: str, images: dict[str, np.ndarray], exposure: float) -> None:
    """sRGB PNGs (datagen's own encoding, at the scene's exposure) of the reference and the arms' first repeat."""
    from PIL import Image

    from datagen.scene_dir.imageio import to_srgb8

    folder.mkdir(parents=True, exist_ok=True)
    for label, image in images.items():
        Image.fromarray(to_srgb8(image, exposure)).save(folder / f"clean-{name}-{label}.png")
    print(f"previews: {folder}/clean-{name}-*.png")


def bench(b: BenchScene, reference_spp: int, repeats: int, previews: Path | None) -> dict:
    """Every arm of one scene, interleaved over `repeats`: figures for results.json (also printed)."""
    import mitsuba as mi

    spec = b.spec
    stock = load_plain(stock_dict(b.plain, spec.render.max_depth))
    ref, ref_noise = reference(b, stock, reference_spp)
    setup = view_setup(spec, b.plain)
    ours, sensor, wavelengths, guide_sensor = setup
    clamped = load_plain(with_clamp(b.plain, spec, CLAMP))
    print(f"{b.name}: wavelengths " + ("from its lamps" if wavelengths is not None else "from the film (no lamp "
                                        "with a spectrum)"))

    def lamps(spp, seed):
        return render_film(ours, sensor, spp, seed, wavelengths).astype(np.float64)

    render(stock, 1, 0), render(ours, 1, 0), render(clamped, 1, 0), lamps(1, 0)     # compile before timing
    render_adaptive(ours, sensor, 4, 0.05, 8, 0, wavelengths=wavelengths)
    render_guides(ours, guide_sensor, spec.render.guide_spp, 0)

    def denoised(spp, seed, factor=1):
        return denoised_view(setup, spp, seed, spec.render.guide_spp, factor, band_pixels)

    factor = spec.render.barrier_spp_factor
    band_pixels = barrier_pixels(b.masks["barrier"]) if factor > 1 and "barrier" in b.masks else None

    settings = SERIES[b.name]
    arms = {   # name: [(setting, fn(seed))]
        "stock": [(s, lambda seed, s=s: render(stock, s, seed)) for s in settings["stock"]],
        "raw": [(s, lambda seed, s=s: render(ours, s, seed)) for s in settings["raw"]],
        "lamps": [(s, lambda seed, s=s: lamps(s, seed)) for s in settings["lamps"]],
        "adaptive": [(t, lambda seed, t=t: render_adaptive(ours, sensor, 9, t, settings["adaptive_max_spp"], seed,
                                                            wavelengths=wavelengths).rgb) for t in settings["adaptive"]],
        "denoised": [(s, lambda seed, s=s: denoised(s, seed)) for s in settings["denoised"]],
        # the recipe's default: denoised, with barrier_spp_factor x the samples where bands are seen
        "bands": [(s, lambda seed, s=s: denoised(s, seed, factor)) for s in settings.get("bands", ())
                  if band_pixels is not None],
        "clamp": [(s, lambda seed, s=s: render(clamped, s, seed)) for s in settings["clamp"]],
    }
    arms = {name: series for name, series in arms.items() if series}
    ref_own = {region: float(ref_noise[m].mean()) for region, m in b.masks.items()}
    runs: dict[tuple[str, object], list[dict]] = {}
    firsts: dict[tuple[str, object], np.ndarray] = {}
    for repeat in range(repeats):              # interleaved: every arm once per repeat, new seeds each repeat
        for a, (name, series) in enumerate(arms.items()):
            for k, (setting, fn) in enumerate(series):
                image, wall, cpu = timed(lambda: fn(1000 * repeat + 100 * (a + 1) + k))
                errs = {region: max(rel_mse(image, ref, m) - ref_own[region], 1e-9) for region, m in b.masks.items()}
                # mean brightness against the reference per region: what the denoiser took away (or added)
                means = {region: float(image[m].mean() / max(ref[m].mean(), 1e-9)) for region, m in b.masks.items()}
                runs.setdefault((name, setting), []).append({"cpu": cpu, "wall": wall, "relmse": errs,
                                                             "mean": means})
                if repeat == 0:
                    firsts[(name, setting)] = image
    figures = {"variant": mi.variant(), "resolution": [spec.cameras[0].width, spec.cameras[0].height],
               "reference": f"stock path, independent sampler, {reference_spp} spp",
               "reference_relmse": ref_own, "repeats": repeats, "wavelengths_from_lamps": wavelengths is not None,
               "region_pixels": {r: int(m.sum()) for r, m in b.masks.items()}}
    table = []
    for name, series in arms.items():
        for setting, _ in series:
            rs = runs[(name, setting)]
            cpu = spread([r["cpu"] for r in rs])
            relmse = {region: spread([r["relmse"][region] for r in rs]) for region in b.masks}
            means = {region: float(np.median([r["mean"][region] for r in rs])) for region in b.masks}
            table.append(f"{name:9s} {str(setting):>5s} {cpu['median']:7.2f} cpu-s ({cpu['min']:.2f}-{cpu['max']:.2f}) "
                         + " ".join(f"{r} {e['median']:.4f}" for r, e in relmse.items())
                         + " | mean vs reference " + " ".join(f"{r} {v:.3f}" for r, v in means.items()))
            figures[f"clean_{name}_{setting}"] = {
                "seconds": cpu["median"], "spread": cpu["max"] - cpu["min"], "cpu_seconds": cpu,
                "wall_seconds": spread([r["wall"] for r in rs]),
                "relmse": {region: e["median"] for region, e in relmse.items()}, "relmse_spread": relmse,
                "mean_vs_reference": means}
        for target in TARGETS:
            per_repeat = [seconds_to([(runs[(name, s)][i]["cpu"], runs[(name, s)][i]["relmse"]["all"])
                                      for s, _ in series], target) for i in range(repeats)]
            key = f"seconds_to_relmse_{str(target).replace('.', 'p')}_{name}"
            figures[key + "_spread"] = spread([t for t, _ in per_repeat])
            figures[key] = figures[key + "_spread"]["median"]
            figures[key + "_extrapolated"] = any(extra for _, extra in per_repeat)
    for tag in ("0p01", "0p002"):
        figures[f"gains_{tag}"] = {stage: figures[f"seconds_to_relmse_{tag}_{slow}"]
                                   / figures[f"seconds_to_relmse_{tag}_{fast}"] for stage, (slow, fast) in STAGES.items()
                                   if slow in arms and fast in arms}
    figures["clean_speedup_vs_stock"] = figures["gains_0p002"]["clean"]
    if "bands" in arms:
        figures["clean_speedup_vs_stock_default"] = figures["gains_0p002"]["clean_default"]
        figures["barrier_spp_factor"] = factor
        figures["band_pixels_share"] = float(band_pixels.mean())
    if "barrier" in b.masks:
        figures["barrier_relmse_denoised"] = figures["clean_denoised_36"]["relmse"]["barrier"]
    clamp_image = firsts[("clamp", settings["clamp"][-1])]
    figures["clamp_darkening"] = float(clamp_image.mean() / ref.mean() - 1)
    barrier = b.masks.get("barrier")
    figures["clamp_darkening_barrier"] = (None if barrier is None
                                          else float(clamp_image[barrier].mean() / ref[barrier].mean() - 1))
    print(f"== {b.name}: {b.describe}; {figures['resolution'][0]}x{figures['resolution'][1]}, reference's own relMSE "
          + " ".join(f"{r} {e:.5f}" for r, e in ref_own.items()))
    print("\n".join(table))
    for target in TARGETS:
        tag = str(target).replace(".", "p")
        shown = []
        for n in arms:
            key = f"seconds_to_relmse_{tag}_{n}"
            s = figures[key + "_spread"]
            shown.append(f"{n} {s['median']:.1f} ({s['min']:.1f}-{s['max']:.1f}){'*' if figures[key + '_extrapolated'] else ''}")
        print(f"cpu-s to relMSE {target}: " + ", ".join(shown))
        print(f"  gains: " + ", ".join(f"{k} {v:.2f}x" for k, v in figures[f"gains_{tag}"].items()))
    print(f"clean speed-up vs stock at relMSE 0.002: {figures['clean_speedup_vs_stock']:.1f}x; clamp {CLAMP} darkens "
          f"the image {100 * figures['clamp_darkening']:.1f} % (* extrapolated)")
    if previews is not None:
        write_previews(previews, b.name, {"reference": ref, **{f"{n}-{s}": firsts[(n, s)] for n, s in
                                                                (("stock", settings["stock"][-1]), ("raw", 36),
                                                                 ("lamps", 36), ("denoised", 16), ("denoised", 36),
                                                                 *((("bands", 16),) if "bands" in arms else ()))}},
                       spec.render.exposure)
    return figures


def choose_reference_spp(b: BenchScene, asked: int | None, default: int) -> int:
    """The reference's spp: as asked, else the most converged one cached for this scene (`make bench-reference`
    renders them), else `default` (rendered now)."""
    if asked is not None:
        return asked
    return next((spp for spp in CONVERGED_SPPS if is_cached(b.identity(spp))), default)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", choices=("barrier", "shelf", "both"), default="both")
    ap.add_argument("--barrier-size", type=int, default=256)
    ap.add_argument("--barrier-reference-spp", type=int, default=None,
                    help="default: the highest of 65536 ... 8192 cached, else 4096 (its own relMSE must sit well "
                         "below the 0.002 target; 2048 spp: about 0.006)")
    ap.add_argument("--resolution", default="612x512", help="the shelf scene's")
    ap.add_argument("--reference-spp", type=int, default=None,
                    help="the shelf scene's; default: the highest of 65536 ... 8192 cached, else 1024")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true",
                    help="barrier 128x128 (bench-quick's equal-noise reference), shelf 306x256 against 512 spp")
    ap.add_argument("--reference-only", action="store_true",
                    help="render (or find cached) the references and stop: `make bench-reference`")
    ap.add_argument("--previews", type=Path, default=None, help="write PNGs of the reference and arms here")
    ap.add_argument("--variant", default=None)
    args = ap.parse_args()
    if args.quick:
        args.barrier_size, args.barrier_reference_spp = 128, 2048
        args.resolution, args.reference_spp = "306x256", 512
    backend.activate(args.variant)
    catalog = load_catalog()
    for name in (("barrier", "shelf") if args.scene == "both" else (args.scene,)):
        began = begin()
        if name == "barrier":
            b = barrier_scene(args.barrier_size, catalog)
            spp = choose_reference_spp(b, args.barrier_reference_spp, 4096)
        else:
            width, height = (int(v) for v in args.resolution.split("x"))
            b = shelf_scene((width, height), catalog)
            spp = choose_reference_spp(b, args.reference_spp, 1024)
        if args.reference_only:
            reference(b, load_plain(stock_dict(b.plain, b.spec.render.max_depth)), spp)
            continue
        figures = bench(b, spp, args.repeats, args.previews)
        record(b.section, figures, {
            "scene": b.describe, "resolution": figures["resolution"],
            "reference": f"stock path, independent sampler, {spp} spp", "repeats": args.repeats, "quick": args.quick,
            "timing": "CPU seconds of the process per render (all renderer threads); medians and ranges over "
                      "interleaved repeats on new seeds"}, began)


if __name__ == "__main__":
    main()
