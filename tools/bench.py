"""`make bench`: seconds per tote scene at 256x256 and 64 spp (the foundation issue's figure), per stage; then
the render time of each material family relative to diffuse (every item of the same scenes in one family).

Prints figures only; nothing here asserts a time. Usage: python tools/bench.py [--scenes N] [--variant V]
"""
from __future__ import annotations

import argparse
import resource
import statistics
import tempfile
import time
from pathlib import Path

from datagen.assets import load_catalog
from datagen.recipe.models import load_recipe, parse_recipe
from datagen.render import backend
from datagen.run.local import run_local

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = ("diffuse", "specular", "transparent", "soft_plastic", "hard_plastic")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=4)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--resolution", default="256x256")
    ap.add_argument("--variant", default=None)
    ap.add_argument("--no-families", action="store_true", help="skip the per-family render cost")
    args = ap.parse_args()
    chosen = backend.activate(args.variant)
    w, h = (int(v) for v in args.resolution.split("x"))
    recipe = load_recipe(ROOT / "scenes" / "tote.yaml").with_overrides(spp=args.spp, resolution=(w, h))
    catalog = load_catalog()
    catalog.prepare(catalog.resolve_pool(recipe.objects.pool))   # bundled assets are built once, not timed
    with tempfile.TemporaryDirectory() as tmp:
        run_local(recipe, catalog, 999, [0], Path(tmp) / "warm", {}, progress=False)   # JIT kernels compile once
        t0 = time.perf_counter()
        outcomes = run_local(recipe, catalog, 0, list(range(args.scenes)), Path(tmp) / "run", {}, progress=False)
        wall = time.perf_counter() - t0
    ok = [o for o in outcomes if o.ok]
    stages = sorted({k for o in ok for k in o.seconds})
    print(f"variant {chosen.variant} ({chosen.reason})")
    print(f"tote scenes {w}x{h} @ {args.spp} spp: {len(ok)}/{len(outcomes)} ok, "
          f"{wall / max(len(ok), 1):.2f} s/scene wall, {60 * len(ok) / wall:.1f} scenes/min")
    for stage in stages:
        values = [o.seconds.get(stage, 0.0) for o in ok]
        print(f"  {stage:<14} mean {statistics.mean(values):7.3f} s   max {max(values):7.3f} s")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")
    if not args.no_families:
        family_costs(recipe, catalog, args.scenes)


def family_costs(recipe, catalog, scenes: int) -> None:
    """Render seconds per scene with every item in one family; same layouts (the layout stream does not depend
    on materials), same spp, kernels compiled before timing."""
    base = None
    print(f"render cost per material family (same {scenes} scenes, every item in the family):")
    for family in FAMILIES:
        objects = recipe.objects.model_copy(update={"materials": {family: 1.0}})
        one = parse_recipe({**recipe.model_dump(mode="json", exclude={"material_families"}),
                            "objects": objects.model_dump(mode="json")})
        with tempfile.TemporaryDirectory() as tmp:
            run_local(one, catalog, 999, [0], Path(tmp) / "warm", {}, progress=False)
            outcomes = run_local(one, catalog, 0, list(range(scenes)), Path(tmp) / "run", {}, progress=False)
        render = statistics.mean(sum(v for k, v in o.seconds.items() if k.startswith("render")) for o in outcomes if o.ok)
        base = base or render
        print(f"  {family:<14} render {render:6.2f} s/scene   x{render / base:4.2f} of diffuse")


if __name__ == "__main__":
    main()
