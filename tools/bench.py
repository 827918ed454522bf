"""`make bench`: seconds per tote scene at 256x256 and 64 spp (the foundation issue's figure), per stage; then
the render time of each material family relative to diffuse (every item of the same scenes in one family).

Arms: tote.yaml as it is, and tote.yaml with every item in one family, for each family. Every arm renders the
same --scenes scenes in this process (kernels compiled by one warm-up scene per arm first); --repeats rounds
(default 3) run every arm once each, interleaved, so drift on a shared machine hits all arms alike. Each figure
is the median over rounds with its range; a family's ratio to diffuse is taken within a round. Wall seconds
per stage come from the pipeline's own stage timer; CPU seconds are the process's (all renderer threads).
Records the figures in bench/results.json (section "scene_cost"); asserts nothing.
Usage: python tools/bench.py [--scenes N] [--repeats R] [--resolution WxH] [--spp N] [--variant V]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_common import begin, record, spread, timed  # noqa: E402

from datagen.assets import load_catalog  # noqa: E402
from datagen.recipe.models import load_recipe, parse_recipe  # noqa: E402
from datagen.render import backend  # noqa: E402
from datagen.run.local import run_local  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = ("diffuse", "specular", "transparent", "soft_plastic", "hard_plastic")


def in_family(recipe, family: str):
    """The recipe with every item in `family` (same layouts: the layout stream does not depend on materials)."""
    objects = recipe.objects.model_copy(update={"materials": {family: 1.0}})
    return parse_recipe({**recipe.model_dump(mode="json", exclude={"material_families"}),
                         "objects": objects.model_dump(mode="json")})


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--resolution", default="256x256")
    ap.add_argument("--variant", default=None)
    ap.add_argument("--no-families", action="store_true", help="skip the per-family render cost")
    args = ap.parse_args()
    began = begin()
    chosen = backend.activate(args.variant)
    w, h = (int(v) for v in args.resolution.split("x"))
    recipe = load_recipe(ROOT / "scenes" / "tote.yaml").with_overrides(spp=args.spp, resolution=(w, h))
    catalog = load_catalog()
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))   # bundled assets are built once, not timed
    arms = {"tote": recipe, **({} if args.no_families else {f: in_family(recipe, f) for f in FAMILIES})}
    rows: dict[str, list[dict]] = {name: [] for name in arms}
    with tempfile.TemporaryDirectory() as tmp:
        for name, arm in arms.items():
            run_local(arm, catalog, 999, [0], Path(tmp) / f"warm-{name}", {}, progress=False)   # compile once
        for repeat in range(args.repeats):
            for name, arm in arms.items():
                outcomes, wall, cpu = timed(lambda: run_local(arm, catalog, 0, list(range(args.scenes)),
                                                              Path(tmp) / f"{name}-{repeat}", {}, progress=False))
                ok = [o for o in outcomes if o.ok]
                stages = {k: statistics.mean(o.seconds.get(k, 0.0) for o in ok) for k in {k for o in ok for k in o.seconds}}
                rows[name].append({"ok": len(ok), "wall": wall / max(len(ok), 1), "cpu": cpu / max(len(ok), 1),
                                   "render": stages.get("render", 0.0), "stages": stages})
    figures = {}
    for name, runs in rows.items():
        stage_names = sorted({k for r in runs for k in r["stages"]})
        figures[name] = {"scenes_ok": [r["ok"] for r in runs], "wall_seconds_per_scene": spread([r["wall"] for r in runs]),
                         "cpu_seconds_per_scene": spread([r["cpu"] for r in runs]),
                         "render_seconds_per_scene": spread([r["render"] for r in runs]),
                         "stage_seconds": {k: spread([r["stages"].get(k, 0.0) for r in runs]) for k in stage_names}}
        if name in FAMILIES and "diffuse" in rows:
            figures[name]["render_vs_diffuse"] = spread([r["render"] / d["render"]
                                                         for r, d in zip(runs, rows["diffuse"])])
    print(f"variant {chosen.variant} ({chosen.reason})")
    t = figures["tote"]
    print(f"tote scenes {w}x{h} @ {args.spp} spp, {args.scenes} scenes x {args.repeats} rounds: "
          f"{t['wall_seconds_per_scene']['median']:.2f} s/scene wall ({t['wall_seconds_per_scene']['min']:.2f}-"
          f"{t['wall_seconds_per_scene']['max']:.2f}), {t['cpu_seconds_per_scene']['median']:.2f} cpu-s/scene")
    for stage, s in t["stage_seconds"].items():
        print(f"  {stage:<14} median {s['median']:7.3f} s   range {s['min']:.3f}-{s['max']:.3f}")
    for family in FAMILIES:
        if family in figures:
            f = figures[family]
            print(f"  {family:<14} render {f['render_seconds_per_scene']['median']:6.2f} s/scene   "
                  f"x{f['render_vs_diffuse']['median']:4.2f} of diffuse ({f['render_vs_diffuse']['min']:.2f}-"
                  f"{f['render_vs_diffuse']['max']:.2f})")
    record("scene_cost", figures, {
        "recipe": "tote.yaml", "resolution": [w, h], "spp": args.spp, "scenes": args.scenes,
        "repeats": args.repeats, "workers": "1, in process (the renderer uses every core)",
        "timing": "per-stage wall seconds from the pipeline's timer, CPU seconds of the process; medians and "
                  "ranges over interleaved rounds; kernels compiled by a warm-up scene per arm first"}, began)


if __name__ == "__main__":
    main()
