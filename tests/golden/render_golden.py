"""Render the golden set (scenes 0 and 1 of the tote and shelf recipes at a tiny size, 4 spp, seed 0) in this
process and print the sha256 of every file written (run logs aside: they hold timings), as JSON.

    python tests/golden/render_golden.py OUT            # print the digests
    python tests/golden/render_golden.py OUT --write    # store them as tests/golden/outputs.json

tests/e2e/test_golden.py runs this in a fresh process and compares with the stored digests, so a refactor
that changes one byte of a scene directory fails."""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import drjit

from datagen.assets import load_catalog
from datagen.recipe.models import load_recipe
from datagen.render import backend
from datagen.run.local import run_local
from versions import package_versions   # tests/golden/versions.py: this script's folder is on sys.path

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parent / "outputs.json"
SETS = {"tote": ("scenes/tote.yaml", (48, 48)), "shelf": ("scenes/shelf.yaml", (64, 48))}
SEED, INDICES, SPP = 0, (0, 1), 4


def digests(out: Path) -> dict[str, str]:
    return {str(p.relative_to(out)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(out.rglob("*")) if p.is_file() and p.relative_to(out).parts[1] != "runs"}


def render(out: Path) -> dict[str, str]:
    chosen = backend.activate()
    drjit.set_thread_count(1)   # one renderer thread: the film's atomic adds then always run in one order
    catalog = load_catalog()
    for name, (recipe_path, resolution) in SETS.items():
        recipe = load_recipe(ROOT / recipe_path).with_overrides(spp=SPP, resolution=resolution)
        outcomes = run_local(recipe, catalog, SEED, INDICES, out / name, {}, progress=False)
        failed = [o.error for o in outcomes if not o.ok]
        if failed:
            raise SystemExit(f"{name}: {failed}")
    return {"variant": chosen.variant, "versions": package_versions(), "files": digests(out)}


if __name__ == "__main__":
    result = render(Path(sys.argv[1]))
    if "--write" in sys.argv[2:]:
        GOLDEN.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    print(json.dumps(result, indent=1, sort_keys=True))
