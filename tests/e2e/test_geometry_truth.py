"""Geometry truth: in settled scenes of each domain's shipped recipe (physics only, no rendering) the render meshes
of items do not interpenetrate each other, their container or the floor beyond MAX_PENETRATION. Five scenes per
domain here; docs/testing.md gives the 50-scene figures of tools/measure_overlap.py."""
import pytest

from datagen.geometry.overlap import MAX_PENETRATION, render_overlaps
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, settle
from datagen.recipe.models import load_recipe

from helpers import ROOT

SCENES = 5


def settled(recipe, catalog, index):
    """Scene `index` as the pipeline would render it: a rejected layout is redrawn with the next attempt."""
    for attempt in range(recipe.max_attempts):
        try:
            return settle(sample_scene(recipe, catalog, 0, index, attempt), recipe.physics, catalog)
        except SceneRejected:
            continue
    return None


@pytest.mark.parametrize("name", ["tote", "shelf", "tabletop"])
def test_render_meshes_of_settled_scenes_do_not_interpenetrate(name, catalog):
    recipe = load_recipe(ROOT / "scenes" / f"{name}.yaml")
    made = 0
    for index in range(SCENES):
        spec = settled(recipe, catalog, index)
        if spec is None:        # the pipeline would record this scene as failed; the others must still pass
            continue
        made += 1
        names = {o.instance_id: o.asset_id for o in spec.objects}
        deep = [(names.get(o.source, o.source), names.get(o.target, o.target), round(1000 * o.depth, 2))
                for o in render_overlaps(spec, catalog) if o.depth > MAX_PENETRATION]
        assert not deep, f"{name} scene {index}: render meshes interpenetrate (source, target, mm): {deep[:5]}"
    assert made >= SCENES - 1, f"{name}: only {made} of {SCENES} scenes settled"
