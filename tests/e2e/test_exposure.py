"""Auto exposure and the warehouse ceiling on real renders (shelf and tabletop at 64x48, 4 spp): the written
PNGs of every view, with and without barriers, stay under 1 % clipped; the reference view's median is within
[0.18, 0.55], and where highlights did not hold the exposure down it is the key; a rerender of scene.json keeps
the metered exposure."""
import json

import numpy as np
import pytest

from datagen.checks.exposure import CLIPPED_MAX, MEDIAN_RANGE, view_exposed
from datagen.recipe.models import load_recipe
from datagen.run.local import run_local
from datagen.run.pipeline import render_spec
from datagen.scene_dir import schema
from datagen.spec.models import SceneSpec

from helpers import ROOT

RECIPES = ("shelf", "tabletop")


@pytest.fixture(scope="module")
def rendered(backend, catalog, tmp_path_factory):
    out = {}
    for name in RECIPES:
        recipe = load_recipe(ROOT / "scenes" / f"{name}.yaml").with_overrides(spp=4, resolution=(64, 48))
        out[name] = tmp_path_factory.mktemp(name)
        outcomes = run_local(recipe, catalog, 0, (0, 1), out[name], {}, progress=False)
        assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    return out


@pytest.mark.parametrize("name", RECIPES)
def test_each_scene_records_its_metering_and_keeps_highlights_below_white(rendered, name):
    for scene in sorted((rendered[name] / schema.SCENES).iterdir()):
        spec = json.loads((scene / schema.SCENE_JSON).read_text())
        render, aim = spec["render"], spec["render"]["auto_exposure"]
        assert aim["metered_median"] > 0 and aim["key_exposure"] == pytest.approx(aim["key"] / aim["metered_median"])
        assert render["exposure"] <= aim["key_exposure"] * (1 + 1e-9)
        assert len(spec["lights"]["panels"]) == 15 and spec["lights"]["sphere"] is None     # the ceiling rows
        for view in spec["views"]:
            for image in (schema.RGB, schema.RGB_NOBARRIER):
                shown = view_exposed(scene, view, image)
                assert shown.clipped < CLIPPED_MAX, (scene.name, view, image, shown)
        ref = view_exposed(scene, spec["views"][0])
        assert render["tone"]["curve"] == "shoulder"
        assert ref.within, (scene.name, ref)          # the highlight shoulder keeps the median up (issue 21's bounds)
        if render["exposure"] == pytest.approx(aim["key_exposure"]):
            # not held down by highlights: the valid pixels' median is the key (camera noise and 8 bits aside)
            assert ref.median == pytest.approx(aim["key"], rel=0.15)
            assert MEDIAN_RANGE[0] <= ref.median <= MEDIAN_RANGE[1]


def test_rerender_keeps_the_recorded_exposure(rendered, catalog):
    scene = sorted((rendered["tabletop"] / schema.SCENES).iterdir())[0]
    spec = SceneSpec.from_json((scene / schema.SCENE_JSON).read_text())
    again = render_spec(spec, catalog)
    assert again.spec.render == spec.render
    assert again.spec.render.exposure != 1.0
