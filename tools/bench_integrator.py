"""Equal-noise benchmark (part of `make bench`): the integrator's and the sampler's gains, separately and together.
A 2x2 of arms renders one fixed scene (a tote of glass and glossy items under a thin translucent sheet):

  stock path + independent      Mitsuba's defaults
  stock path + multijitter      the sampler alone
  datagen_path + independent    the integrator alone
  datagen_path + multijitter    datagen's defaults

The reference is stock `path` with the independent sampler at --reference-spp (never datagen_path, the
integrator under test: a bias of datagen_path then counts against it), in two independent halves whose
difference estimates its own relMSE, which is subtracted from every arm's. It is cached under
.cache/bench-references/ by a hash of the scene, the spp, Mitsuba's version and variant and render/'s code.
relMSE = mean over pixels and channels of (X - R)^2 / (R^2 + 0.01).

Each arm renders a series of spp (4, 8, ... --max-spp); every (arm, spp) render is repeated --repeats times
(default 3), the arms interleaved within each repeat and every repeat on new seeds, so load drift on a shared
machine hits every arm alike. Per repeat, each arm's CPU seconds to relMSE 0.01 are interpolated in log-log
between its series' points (extrapolated as relMSE ~ 1/time beyond them, flagged); gains are ratios within a
repeat, reported as median and range over repeats. CPU seconds (process time, all renderer threads) are the
measure; wall seconds are recorded beside them. spp counts the samples actually taken (multijitter rounds
some counts up: 128 -> 132).
Usage: python tools/bench_integrator.py [--size 256] [--reference-spp 2048] [--max-spp 64] [--repeats 3]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import begin, cached_reference, record, rel_mse, scene_digest, seconds_to, spread, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.layouts.scene import sample_scene  # noqa: E402
from datagen.physics.settle import SceneRejected, settle  # noqa: E402
from datagen.recipe.models import load_recipe, parse_recipe  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.render.objects import to_objects  # noqa: E402
from datagen.render.scene_dict import build_scene_dict  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SHEET = "barrier_sheet"


def benchmark_scene(size: int, catalog=None):
    """tote.yaml scene with glass and glossy items, settled, plus a 1 mm-class thin sheet over the tote rim (shape
    SHEET of the scene dict; not in the spec): `make bench`'s barrier scene, here and in bench_clean.py."""
    import mitsuba as mi

    data = load_recipe(ROOT / "scenes" / "tote.yaml").model_dump(mode="json", exclude={"material_families"})
    data["objects"] = {**data["objects"], "materials": {"transparent": 1, "specular": 1}, "count": 6}
    data["camera"] = {**data["camera"], "resolution": [size, size]}
    recipe = parse_recipe(data, "equal-noise benchmark")
    catalog = load_catalog() if catalog is None else catalog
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
    scene_dict[SHEET] = {
        "type": "rectangle", "bsdf": {"type": "thindielectric", "int_ior": 1.49,
                                      "specular_transmittance": {"type": "rgb", "value": [0.92, 0.95, 0.9]}},
        "to_world": mi.ScalarTransform4f(np.asarray(tote.pose).tolist()).translate([0, 0, inner[2] + 0.002])
                    .scale([inner[0] / 2 + 0.02, inner[1] / 2 + 0.02, 1])}
    return scene_dict, spec


RR_DEPTH = 8    # Russian roulette from this depth in every arm: the tote recipes' render.rr_depth


def reference_identity(scene_dict: dict, max_depth: int, rr_depth: int, spp: int) -> str:
    """The cache identity of the barrier scene's stock `path` reference (independent sampler, `spp` in two
    halves): bench_clean.py names the same, so both benchmarks share one cached reference."""
    import mitsuba as mi

    return (f"equal-noise|{scene_digest({**scene_dict, 'integrator': None})}|stock path independent|{max_depth}|"
            f"{rr_depth}|{spp}|{mi.__version__}|{mi.variant()}")


def load_with(scene_dict: dict, integrator: str, max_depth: int, sampler: str):
    import mitsuba as mi

    from datagen.render.integrator import register

    register()
    d = dict(scene_dict)
    d["integrator"] = {"type": integrator, "max_depth": max_depth, "rr_depth": RR_DEPTH}
    for key, value in d.items():
        if key.startswith("sensor_") and isinstance(value, dict):
            d[key] = {**value, "sampler": {"type": sampler}}
    return mi.load_dict(to_objects(d), optimize=False)


ARMS = (("stock_independent", "path", "independent"), ("stock_multijitter", "path", "multijitter"),
        ("datagen_independent", "datagen_path", "independent"), ("datagen_multijitter", "datagen_path", "multijitter"))
GAINS = {   # name: (slower arm, faster arm)
    "integrator_with_independent": ("stock_independent", "datagen_independent"),
    "integrator_with_multijitter": ("stock_multijitter", "datagen_multijitter"),
    "sampler_with_stock": ("stock_independent", "stock_multijitter"),
    "sampler_with_datagen": ("datagen_independent", "datagen_multijitter"),
    "both": ("stock_independent", "datagen_multijitter"),
}


def render(scene, spp: int, seed: int) -> tuple[np.ndarray, int]:
    """(image, samples per pixel actually taken)."""
    import mitsuba as mi

    image = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]
    return image, int(scene.sensors()[0].sampler().sample_count())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--reference-spp", type=int, default=2048)
    ap.add_argument("--max-spp", type=int, default=64)
    ap.add_argument("--max-depth", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--variant", default=None)
    args = ap.parse_args()
    began = begin()
    chosen = backend.activate(args.variant)
    scene_dict, spec = benchmark_scene(args.size)
    scenes = {name: load_with(scene_dict, integrator, args.max_depth, sampler) for name, integrator, sampler in ARMS}
    identity = reference_identity(scene_dict, args.max_depth, RR_DEPTH, args.reference_spp)
    ref, ref_noise_map, was_cached = cached_reference(
        identity, lambda seed: render(scenes["stock_independent"], args.reference_spp // 2, seed)[0])
    ref_noise = float(ref_noise_map.mean())
    print(f"reference: stock path, independent sampler, {args.reference_spp} spp "
          f"({'cached' if was_cached else 'rendered'}; its own relMSE {ref_noise:.5f})")
    for scene in scenes.values():
        render(scene, 1, 0)                          # compile the kernels before timing
    spps = [s for s in (4, 8, 16, 32, 64, 128, 256) if s <= args.max_spp]
    runs: dict[tuple[str, int], list[dict]] = {}
    for repeat in range(args.repeats):
        for spp in spps:
            for name, scene in scenes.items():     # interleaved: the arms back to back at each spp
                (image, taken), wall, cpu = timed(lambda: render(scene, spp, 1000 * repeat + spp))
                runs.setdefault((name, spp), []).append({
                    "spp": taken, "wall": wall, "cpu": cpu,
                    "relmse": max(rel_mse(image, ref) - ref_noise, 1e-9)})
    to_target: dict[str, list[float]] = {name: [] for name, *_ in ARMS}
    extrapolated: dict[str, bool] = {}
    for repeat in range(args.repeats):
        for name in to_target:
            points = [(runs[(name, spp)][repeat]["cpu"], runs[(name, spp)][repeat]["relmse"]) for spp in spps]
            seconds, extra = seconds_to(points, 0.01)
            to_target[name].append(seconds)
            extrapolated[name] = extrapolated.get(name, False) or extra
    figures = {"reference_relmse": ref_noise, "arms": {}, "gains": {}}
    for name, integrator, sampler in ARMS:
        rows = [{"spp": runs[(name, s)][0]["spp"], "relmse": spread([r["relmse"] for r in runs[(name, s)]]),
                 "cpu_seconds": spread([r["cpu"] for r in runs[(name, s)]]),
                 "wall_seconds": spread([r["wall"] for r in runs[(name, s)]])} for s in spps]
        figures["arms"][name] = {"integrator": integrator, "sampler": sampler, "series": rows,
                                 "cpu_seconds_to_relmse_0p01": spread(to_target[name]),
                                 "extrapolated": extrapolated[name]}
        t = figures["arms"][name]["cpu_seconds_to_relmse_0p01"]
        print(f"{name:20s} " + "  ".join(f"{r['spp']}spp {r['relmse']['median']:.4f} ({r['cpu_seconds']['median']:.1f} "
                                         f"cpu-s)" for r in rows)
              + f"  -> relMSE 0.01 in {t['median']:.1f} cpu-s ({t['min']:.1f}-{t['max']:.1f})"
              + (" extrapolated" if extrapolated[name] else ""))
    for gain, (slow, fast) in GAINS.items():
        ratios = [a / b for a, b in zip(to_target[slow], to_target[fast])]
        figures["gains"][gain] = {"slower": slow, "faster": fast, **spread(ratios)}
        g = figures["gains"][gain]
        print(f"gain {gain:30s} {g['median']:.2f}x ({g['min']:.2f}-{g['max']:.2f}) = {slow} / {fast}")
    record("equal_noise", figures, {
        "scene": "tote.yaml, 6 glass and glossy items (seed 2024, scene 0), a thin tinted sheet over the rim",
        "size": [args.size, args.size], "reference": f"stock path, independent sampler, {args.reference_spp} spp",
        "spp_series": spps, "max_depth": args.max_depth, "repeats": args.repeats, "target_relmse": 0.01,
        "timing": "CPU seconds of the process per render (all renderer threads); median and range over repeats"}, began)


if __name__ == "__main__":
    main()
