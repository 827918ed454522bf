"""render.rr_depth: the depth Russian roulette starts at, from the recipe to the integrator and scene.json
(tools/measure_rr_depth.py measures what it buys; tests/render/test_integrator.py that roulette stays unbiased)."""
from types import SimpleNamespace

from datagen.recipe.models import load_recipe
from datagen.render.scene_dict import integrator_dict
from datagen.spec.models import RenderSpec

from helpers import ROOT


def test_shelf_recipes_start_roulette_at_3_and_the_rest_at_8():
    depths = {name: load_recipe(ROOT / "scenes" / f"{name}.yaml").render.rr_depth
              for name in ("shelf", "shelf_kiva", "tote", "tabletop")}
    assert depths == {"shelf": 3, "shelf_kiva": 3, "tote": 8, "tabletop": 8}


def test_rr_depth_reaches_the_integrator():
    render = RenderSpec(spp=4, max_depth=16, rr_depth=3, exposure=1.0, seed=0)
    integrator = integrator_dict(SimpleNamespace(render=render), {})
    assert integrator == {"type": "path", "max_depth": 16, "rr_depth": 3}


def test_a_scene_json_written_before_rr_depth_was_recorded_renders_as_it_did():
    old = RenderSpec.model_validate({"spp": 4, "max_depth": 16, "exposure": 1.0, "seed": 0})
    assert old.rr_depth == 8
