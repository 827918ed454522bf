"""The Mitsuba scene dict is plain data (numbers, strings, lists, numpy arrays, references by name), and for a
fixed seed it equals the stored one (tests/golden/scene_dicts.json): the tote, shelf and tabletop recipes' scene
0 of seed 0, before physics. Arrays are compared by dtype, shape and sha256; file paths relative to the
checkout and the asset cache.

    PYTHONPATH=tests python tests/render/test_scene_dict.py --write     # store the dicts again (after a deliberate change)"""
import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from datagen.assets import cache_dir, load_catalog
from datagen.layouts.scene import sample_scene
from datagen.recipe.models import load_recipe
from datagen.render import backend as render_backend
from datagen.render.scene_dict import build_scene_dict
from golden.versions import package_versions, version_mismatch

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "scene_dicts.json"
RECIPES = {"tote": (48, 48), "shelf": (64, 48), "tabletop": (64, 48)}


def plain(node):
    """The dict as JSON-ready data; anything that is not plain data (a Mitsuba object) raises TypeError."""
    if isinstance(node, dict):
        return {str(k): plain(v) for k, v in node.items()}
    if isinstance(node, np.ndarray):
        return {"ndarray": str(node.dtype), "shape": list(node.shape),
                "sha256": hashlib.sha256(np.ascontiguousarray(node).tobytes()).hexdigest()}
    if isinstance(node, (list, tuple)):
        return [plain(v) for v in node]
    if isinstance(node, (bool, np.bool_)):
        return bool(node)
    if isinstance(node, (int, np.integer)):
        return int(node)
    if isinstance(node, (float, np.floating)):
        return float(node)
    if isinstance(node, str):   # file references by name, from wherever this checkout and its cache live
        for prefix, name in ((str(cache_dir()), "$CACHE"), (str(ROOT), "$ROOT")):
            if node.startswith(prefix + "/"):
                return name + node[len(prefix):]
        return node
    if node is None:
        return node
    raise TypeError(f"not plain data: {type(node).__module__}.{type(node).__name__}")


def scene_dicts(catalog) -> dict:
    out = {}
    for name, resolution in RECIPES.items():
        recipe = load_recipe(ROOT / "scenes" / f"{name}.yaml").with_overrides(spp=4, resolution=resolution)
        scene, labels = build_scene_dict(sample_scene(recipe, catalog, 0, 0), catalog)
        out[name] = {"scene": plain(scene), "labels": {k: [v.instance, v.semantic, v.material] for k, v in labels.items()}}
    return out


def test_scene_dict_is_plain_data_and_matches_the_stored_one(backend, catalog):
    stored = json.loads(GOLDEN.read_text())
    if stored["variant"] != backend.variant:
        pytest.skip(f"stored with {stored['variant']}; this machine renders with {backend.variant}")
    other = version_mismatch(stored)
    if other:   # make setup installs the stored versions (constraints.txt)
        pytest.skip(f"stored with other package versions (stored, installed): {other}")
    now = json.loads(json.dumps(scene_dicts(catalog)))
    for name in RECIPES:
        assert list(now[name]["scene"]) == list(stored["dicts"][name]["scene"]), f"{name}: keys or their order"
        for key, value in stored["dicts"][name]["scene"].items():
            assert now[name]["scene"][key] == value, f"{name}: scene[{key!r}] differs from the stored dict"
        assert now[name]["labels"] == stored["dicts"][name]["labels"], f"{name}: labels"


if __name__ == "__main__" and "--write" in sys.argv:
    chosen = render_backend.activate()
    GOLDEN.write_text(json.dumps({"variant": chosen.variant, "versions": package_versions(),
                                  "dicts": scene_dicts(load_catalog())}, indent=1) + "\n")
    print(f"wrote {GOLDEN}")
