"""Scenes of one recipe share one compiled render kernel (kernel_palette.py), and what makes that possible
(datagen's dielectric plugins, metals on one grid, uv scales drawn into the pixels) renders what Mitsuba's own
plugins render."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from helpers import ROOT, render_recipes

RECIPES = [p for p in render_recipes() if p.stem != "tote_scans"]   # tote_scans needs a library


@pytest.fixture(scope="module")
def jit(backend):
    if backend.variant.startswith("scalar"):
        pytest.skip("scalar variants compile no kernels")
    return backend


def _sphere_scene(bsdf: dict, integrator: str = "path"):
    import mitsuba as mi

    tint = {"type": "rgb", "value": [0.9, 0.6, 0.8]}
    sheet = {"type": "thindielectric", "int_ior": 1.5, "specular_transmittance": tint}
    if bsdf["type"].startswith("datagen_"):
        sheet["type"] = "datagen_thindielectric"
    return mi.load_dict({
        "type": "scene", "integrator": {"type": integrator, "max_depth": 12},
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": mi.ScalarTransform4f().look_at([0, -3, 1.2], [0, 0, 0.3], [0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": 48, "height": 48}, "sampler": {"type": "independent"}},
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [0.3, 0.3, 0.3]}},
        "light": {"type": "sphere", "center": [1, -1, 3], "radius": 0.3,
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [30, 30, 30]}}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale([3, 3, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard"}}},
        "ball": {"type": "sphere", "center": [0, 0, 0.5], "radius": 0.5, "bsdf": bsdf},
        # a thin sheet between the ball and the camera: the straight-through lobe and shadow rays through it
        "sheet": {"type": "rectangle", "bsdf": sheet,
                  "to_world": mi.ScalarTransform4f().translate([0.3, -1.2, 0.5]).rotate([1, 0, 0], 80).scale([0.6, 0.6, 1])},
    })


@pytest.mark.parametrize("integrator", ["path", "datagen_path"])
def test_datagen_dielectrics_render_what_mitsubas_render(jit, integrator):
    import mitsuba as mi

    from datagen.render.bsdfs import register
    from datagen.render.integrator import register as register_integrator

    register()
    register_integrator()
    glass = {"int_ior": 1.47, "specular_transmittance": {"type": "rgb", "value": [0.9, 0.6, 0.8]}}
    theirs = np.array(mi.render(_sphere_scene({"type": "dielectric", **glass}, integrator), spp=32, seed=3))
    ours = np.array(mi.render(_sphere_scene({"type": "datagen_dielectric", **glass}, integrator), spp=32, seed=3))
    assert theirs.mean() > 0.05
    # same samples, same arithmetic: equal up to float rounding
    assert np.abs(ours - theirs).max() < 1e-5


def test_metals_on_the_shared_grid_match_mitsubas_measured_spectra(jit):
    import mitsuba as mi

    from datagen.render.materials import _conductor

    for metal in ("Au", "Cu", "Cr"):
        theirs = np.array(mi.render(_sphere_scene({"type": "roughconductor", "alpha": 0.2, "material": metal}), spp=32, seed=1))
        ours = np.array(mi.render(_sphere_scene(_conductor({"type": "roughconductor", "alpha": 0.2, "material": metal})),
                                  spp=32, seed=1))
        ball = theirs.mean(-1) > 0   # everywhere; the ball is most of the picture
        assert abs(ours[ball].mean() / theirs[ball].mean() - 1) < 0.01, metal


def test_tiling_is_drawn_into_the_pixels():
    from datagen.materials.textures import _retiled, height_map, texture_image

    params = {"colours": [[0.1, 0.2, 0.3], [0.8, 0.7, 0.1]], "frequency": 4.0}
    assert np.array_equal(texture_image("checks", params, 3, 64, tiles=2.0),
                          texture_image("checks", {**params, "frequency": 8.0}, 3, 64))
    assert np.array_equal(height_map({"frequency": 6.0}, 5, 64, tiles=1.5), height_map({"frequency": 9.0}, 5, 64))
    label = np.random.default_rng(0).uniform(size=(64, 64, 3))
    twice = _retiled(label, 2.0)
    assert np.array_equal(twice[:32], twice[32:]) and np.array_equal(twice[:, :32], twice[:, 32:])


@pytest.mark.parametrize("recipe_path", RECIPES, ids=[p.stem for p in RECIPES])
def test_the_palette_holds_every_bsdf_a_recipe_draws(jit, catalog, recipe_path: Path):
    from datagen.layouts.scene import sample_scene
    from datagen.recipe.models import load_recipe
    from datagen.render.kernel_palette import missing
    from datagen.render.scene_dict import build_scene_dict

    recipe = load_recipe(recipe_path).with_overrides(spp=1, resolution=(16, 16))
    drawn: list = []
    for index in range(6):
        build_scene_dict(sample_scene(recipe, catalog, 0, index, 0), catalog, drawn)
    assert len(drawn) > 6
    assert missing(recipe, catalog, drawn) == []


REUSE_SCRIPT = """
import json, sys
import drjit as dr
sys.path.insert(0, sys.argv[1])
from helpers import tiny_recipe
from datagen.render import backend, kernel_palette
from datagen.assets import load_catalog
from datagen.physics.settle import SceneRejected, settle
from datagen.run.pipeline import render_spec
from datagen.layouts.scene import sample_scene

backend.activate(None)
catalog = load_catalog()
recipe = tiny_recipe().with_overrides(spp=2, resolution=(24, 24))
kernel_palette.hold(recipe, catalog)    # as a worker does before its first scene
specs = []
for index in range(40):
    try:
        specs.append(settle(sample_scene(recipe, catalog, 7, index, 0), recipe.physics, catalog))
    except SceneRejected:
        continue
    if len(specs) == 4:
        break
dr.set_flag(dr.JitFlag.KernelHistory, True)
compiled = []
for spec in specs:
    dr.kernel_history()
    render_spec(spec, catalog)
    backend.release_memory()    # as a worker does after each scene: it must cost no recompile
    kernels = [k for k in dr.kernel_history() if k["type"] == dr.KernelType.JIT]
    compiled.append([k["operation_count"] for k in kernels if not k["cache_hit"]])
print(json.dumps({"compiled": compiled, "materials": [sorted(o.material.bsdf["type"] for o in s.objects) for s in specs],
                  "spheres": [sum(o.primitive is not None and o.primitive.type == "sphere" for o in s.objects) for s in specs]}))
"""


def test_later_scenes_of_a_recipe_compile_no_kernel(jit, tmp_path):
    """In a fresh process (a worker) with an empty kernel cache: the first scene compiles the path tracer, the
    next three, with other materials and shapes, reuse it and the ray casts; at most a small one-off setup
    kernel (a texture format conversion seen first in a later scene) compiles."""
    import json
    import os
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", REUSE_SCRIPT, str(Path(__file__).resolve().parents[1])], capture_output=True,
                          text=True, env={**os.environ, "DRJIT_CACHE_DIR": str(tmp_path)}, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert len({tuple(m) for m in result["materials"]}) == 4      # the scenes draw different material mixes
    assert max(result["compiled"][0]) > 5000                        # scene 0 compiled the path tracer
    assert all(ops < 100 for later in result["compiled"][1:] for ops in later), result["compiled"]
