"""Adaptive sampling (render/adaptive.py) and the opt-in firefly clamp: the pixel-list render loop records what
Mitsuba's own loop records, samples go where the noise is, the image stays unbiased, passes reuse one kernel, and
the clamp only ever darkens, by a bounded amount, while removing fireflies."""
from __future__ import annotations

import numpy as np
import pytest

from helpers import box_hdrfilm, top_down_sensor

WIDTH, HEIGHT = 48, 32


@pytest.fixture(scope="module")
def jit(backend):
    if backend.variant.startswith("scalar"):
        pytest.skip("adaptive passes are written for the JIT variants")
    return backend


def _scene(film: dict, integrator: dict | None = None, caustic: bool = True):
    """A floor under a ball. caustic: a glass ball lit by a small, very bright sphere light on the left half (the
    caustic and its fireflies), the right half lit by a constant environment only (little noise); else a glossy
    ball on a checkered floor under a large light (noise without heavy tails, for comparing estimators)."""
    import mitsuba as mi

    light = {"radius": 0.12, "value": 700} if caustic else {"radius": 0.4, "value": 60}
    return mi.load_dict({
        "type": "scene", "integrator": integrator or {"type": "path", "max_depth": 8},
        "sensor": top_down_sensor(film),
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [0.4, 0.4, 0.4]}},
        "light": {"type": "sphere", "center": [-1.2, 0, 2.5], "radius": light["radius"],
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [light["value"]] * 3}}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale([3, 3, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.6, 0.6, 0.6]}
                           if caustic else {"type": "checkerboard"}}},
        "ball": {"type": "sphere", "center": [-1.0, 0, 0.5], "radius": 0.45,
                 "bsdf": {"type": "dielectric"} if caustic else {"type": "roughplastic"}},
    })


def _hdrfilm():
    return box_hdrfilm(WIDTH, HEIGHT)


def _specfilm():
    film = {"type": "specfilm", "width": WIDTH, "height": HEIGHT, "rfilter": {"type": "box"}}
    for k, (name, peak) in enumerate((("red", 600), ("green", 540), ("blue", 460))):
        film[f"band{k + 1}_{name}"] = {"type": "spectrum", "value": [(peak - 80, 0.0), (peak, 1.0), (peak + 80, 0.0)]}
    return film


@pytest.mark.parametrize("film", [_hdrfilm, _specfilm], ids=["hdrfilm", "specfilm"])
def test_the_pixel_loop_records_what_mitsubas_loop_records(jit, film):
    import mitsuba as mi

    from datagen.render.loop import render_pixels

    scene = _scene(film(), caustic=False)
    theirs = np.array(mi.render(scene, spp=256, seed=1), dtype=np.float64)[..., :3]
    ours = render_pixels(scene, scene.sensors()[0], np.arange(WIDTH * HEIGHT), 256, 2).reshape(HEIGHT, WIDTH, 3)
    assert theirs.mean() > 0.05
    # the same estimator with other samples: image means within 0.5 % (measured: 0.05 %, the renders' spread
    # 0.05 %), and per pixel the difference is noise: a median 3 % at 256 spp
    assert abs(ours.mean() / theirs.mean() - 1) < 0.005
    assert np.median(np.abs(ours - theirs) / np.maximum(theirs, 1e-3)) < 0.05


def test_samples_go_where_the_noise_is_and_the_image_stays_unbiased(jit):
    import drjit as dr
    import mitsuba as mi

    from datagen.render.adaptive import TILE, render_adaptive

    scene = _scene(_hdrfilm())
    sensor = scene.sensors()[0]
    dr.set_flag(dr.JitFlag.KernelHistory, True)
    render_adaptive(scene, sensor, 8, 0.01, 128, 5)      # compiles the pass kernel
    dr.kernel_history()
    done = render_adaptive(scene, sensor, 8, 0.01, 128, 6)
    compiled = [k for k in dr.kernel_history() if k["type"] == dr.KernelType.JIT and not k["cache_hit"]]
    dr.set_flag(dr.JitFlag.KernelHistory, False)
    assert not [k for k in compiled if k["operation_count"] > 1000], "a later pass compiled the path tracer again"

    tiles = done.spp[::TILE, ::TILE]
    assert done.spp.min() >= 8 and done.spp.max() <= 128
    assert tiles[:, :tiles.shape[1] // 2].mean() > 1.5 * tiles[:, -1].mean()    # the caustic side got more
    reference = np.array(mi.render(scene, spp=2048, seed=99), dtype=np.float64)[..., :3]
    # unbiased: 4 adaptive renders average to the converged image (one render's mean spreads 2.9 %; averaging
    # in the samples that chose the counts made it 17 % dark with a smaller, brighter light)
    means = [render_adaptive(scene, sensor, 8, 0.01, 128, seed).rgb.mean() for seed in (11, 12, 13, 14)]
    assert abs(np.mean(means) / reference.mean() - 1) < 0.05


def test_the_clamp_darkens_a_little_and_removes_fireflies(jit):
    import mitsuba as mi

    from datagen.render.integrator import register

    register()
    unclamped = np.array(mi.render(_scene(_hdrfilm(), {"type": "datagen_path", "max_depth": 8}), spp=16, seed=3))
    clamped = np.array(mi.render(_scene(_hdrfilm(), {"type": "datagen_path", "max_depth": 8, "clamp": 4.0}),
                                 spp=16, seed=3))
    # same samples: the clamp can only lower a pixel, and it lowers the brightest outliers most
    assert (clamped <= unclamped + 1e-5).all()
    assert clamped.max() < 0.5 * unclamped.max()
    assert 0.5 < clamped.mean() / unclamped.mean() <= 1.0


def test_a_recipe_with_a_target_error_writes_its_samples_per_pixel(jit, catalog, tmp_path):
    from PIL import Image

    from helpers import tiny_recipe

    from datagen.layouts.scene import sample_scene
    from datagen.physics.settle import SceneRejected, settle
    from datagen.run.pipeline import render_spec
    from datagen.scene_dir.writer import write_scene

    recipe = tiny_recipe().with_overrides(spp=4, resolution=(48, 32))
    recipe = recipe.model_copy(update={"render": recipe.render.model_copy(update={"target_error": 0.05})})
    for index in range(8):
        try:
            spec = settle(sample_scene(recipe, catalog, 3, index, 0), recipe.physics, catalog)
            break
        except SceneRejected:
            continue
    assert spec.render.max_spp == 16      # 4 x spp unless the recipe says
    write_scene(tmp_path, render_spec(spec, catalog))
    spp = np.array(Image.open(next(tmp_path.glob("scenes/*/*/spp.png"))))
    assert spp.shape == (32, 48) and spp.min() >= 4 and spp.max() <= 16 and (spp % 4 == 0).all()


def test_recipes_name_the_sampling_options_they_get_wrong():
    from pydantic import ValidationError

    from helpers import tiny_recipe

    render = tiny_recipe().render
    for bad, words in (({"max_spp": 128}, "set target_error"), ({"target_error": 0.01, "max_spp": 2}, "below spp"),
                       ({"clamp": 10.0, "integrator": "path"}, "datagen_path")):
        with pytest.raises(ValidationError, match=words):
            type(render).model_validate({**render.model_dump(), **bad})


def test_report_shows_the_samples_an_adaptive_run_spent(jit, catalog, tmp_path):
    from helpers import tiny_recipe

    from datagen.run.pipeline import generate_scene
    from datagen.run.report import format_summary, summarise
    from datagen.run.runlog import RunLog

    recipe = tiny_recipe().with_overrides(spp=4, resolution=(32, 24))
    recipe = recipe.model_copy(update={"render": recipe.render.model_copy(update={"target_error": 0.05,
                                                                                    "max_spp": 16})})
    run = RunLog(tmp_path, {"recipe": recipe.name})
    outcomes = [generate_scene(recipe, catalog, 5, index, tmp_path) for index in range(2)]
    for outcome in outcomes:
        run.scene(outcome)
    run.close({})
    assert all(o.ok for o in outcomes)
    spp = summarise(tmp_path)["spp"]
    assert 4 <= spp["min"] <= spp["mean"] <= spp["max"] <= 16
    assert "samples per pixel spent" in format_summary(summarise(tmp_path))
