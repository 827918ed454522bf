"""Recipes fail at once, naming file, key and expectation."""
from pathlib import Path

import pytest
import yaml

from datagen.assets import AssetError, load_catalog
from datagen.recipe.models import RecipeError, load_recipe

from helpers import ROOT, render_recipes

GOOD = yaml.safe_load((ROOT / "scenes" / "tote.yaml").read_text())


def write(tmp_path: Path, data) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def broken(**sections):
    data = yaml.safe_load(yaml.safe_dump(GOOD))
    for dotted, value in sections.items():
        node = data
        *parents, leaf = dotted.split("__")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return data


@pytest.mark.parametrize("change, key, expected", [
    ({"render__spp": -4}, "render.spp", "greater than 0"),
    ({"render__spp": "many"}, "render.spp", "valid integer"),
    ({"tote__inner_size": [0.0, 0.3, 0.1]}, "tote.inner_size", "> 0"),
    ({"tote__wall_thickness": {"uniform": [-0.01, 0.01]}}, "tote.wall_thickness", "> 0"),
    ({"objects__pool": []}, "objects.pool", "at least 1"),
    ({"objects__count": {"uniform": [5, 2]}}, "objects.count", "lo <= hi"),
    ({"objects__count": {"uniform": [1.5, 2.5]}}, "objects.count", "whole numbers"),
    ({"objects__materials": {"wood": 1.0}}, "objects.materials.wood", "unknown material family 'wood'; families in"),
    ({"objects__materials": {"specular/brass": 1.0}}, "objects.materials.specular/brass",
     "has no variant 'brass'; variants: conductor, glossy_plastic"),
    ({"render__spp_count": 3}, "render.spp_count",
     "unknown key; expected one of: auto_exposure, barrier_spp_factor, camera_response, clamp, denoise, depth_back, exposure, guide_spp, "
     "integrator, keep_noisy, light_selection, linear_exr, max_depth, max_spp, rr_depth, sampler, spp, target_error"),
    ({"render__camera_response": "webcam"}, "render.camera_response", "expected one of cie, industrial_rgb"),
    ({"lighting__sphere__spectrum": "sodium"}, "lighting.sphere.spectrum", "unknown spectrum 'sodium'"),
    ({"lighting__sphere__temperature_k": 500}, "lighting.sphere.temperature_k", ">= 1000"),
    ({"lighting__panels__count": {"uniform": [1, 3]}}, "lighting.panels.count", "whole numbers"),
    ({"camera__fov_deg": 200}, "camera.fov_deg", "less than 180"),
    ({"lighting__environment": {"type": "hdri"}}, "lighting.environment", "needs a path"),
    ({"floor__color": [0.2, 0.2]}, "floor.color", "expected 3 value(s)"),
])
def test_bad_values_name_file_key_and_expectation(tmp_path, change, key, expected):
    path = write(tmp_path, broken(**change))
    with pytest.raises(RecipeError) as err:
        load_recipe(path)
    message = str(err.value)
    assert message.startswith(f"{path}: {key}: "), message
    assert expected in message, message


def test_unknown_top_level_key_lists_the_valid_ones(tmp_path):
    data = dict(GOOD, objcts={})
    with pytest.raises(RecipeError, match=r"bad.yaml: objcts: unknown key; expected one of: camera, floor"):
        load_recipe(write(tmp_path, data))


def test_missing_file_and_broken_yaml(tmp_path):
    with pytest.raises(RecipeError, match="recipe file not found"):
        load_recipe(tmp_path / "nope.yaml")
    with pytest.raises(RecipeError, match="not valid YAML"):
        load_recipe(write(tmp_path, "name: [unclosed"))
    with pytest.raises(RecipeError, match="expected a mapping"):
        load_recipe(write(tmp_path, "- just a list"))


def test_unknown_asset_in_pool_names_the_entry(tmp_path):
    recipe = load_recipe(write(tmp_path, broken(objects__pool=["duck", "category:nothing"])))
    with pytest.raises(AssetError, match=r"objects.pool\[1\]: no asset matches 'category:nothing'"):
        load_catalog().resolve_pool(recipe.objects.pool)


def test_missing_hdri_is_reported_before_rendering(tmp_path):
    data = broken(lighting__environment={"type": "hdri", "path": "missing.hdr"})
    with pytest.raises(RecipeError, match="lighting.environment.path: no HDRI at 'missing.hdr'"):
        load_recipe(write(tmp_path, data))


def test_every_shipped_recipe_is_valid():
    catalog = load_catalog()
    for path in render_recipes():
        recipe = load_recipe(path)
        if recipe.objects.pool == ("origin:library",):   # needs imported assets; test_real_assets.py renders it
            continue
        assert catalog.resolve_pool(recipe.objects.pool), path


def test_digest_changes_with_content():
    a = load_recipe(ROOT / "scenes" / "tote.yaml")
    assert a.digest() == load_recipe(ROOT / "scenes" / "tote.yaml").digest()
    assert a.digest() != a.with_overrides(spp=7).digest()


def test_recipe_is_frozen():
    recipe = load_recipe(ROOT / "scenes" / "tote.yaml")
    with pytest.raises(Exception):
        recipe.render.spp = 3


@pytest.mark.parametrize("value, expected", [
    ({"choice": [None]}, "finite"), (float("nan"), "finite"), ({"uniform": [0, float("inf")]}, "finite"),
    ({"choice": [{"r": 1}]}, "choice options must be numbers"), ({"gauss": [0, 1]}, "expected a number"),
])
def test_unusable_distributions_are_refused(tmp_path, value, expected):
    with pytest.raises(RecipeError, match=expected) as err:
        load_recipe(write(tmp_path, broken(tote__yaw_deg=value)))
    assert "tote.yaw_deg" in str(err.value)


def test_distribution_keys_in_any_order(tmp_path):
    recipe = load_recipe(write(tmp_path, broken(tote__yaw_deg={"weights": [1, 3], "choice": [0, 5]})))
    assert recipe.tote.yaw_deg.choice == (0, 5)


def test_hdri_path_is_kept_as_written(tmp_path, monkeypatch):
    (tmp_path / "env.hdr").write_bytes(b"")
    monkeypatch.chdir(tmp_path)
    recipe = load_recipe(write(tmp_path, broken(lighting__environment={"type": "hdri", "path": "env.hdr"})))
    assert recipe.lighting.environment.path == "env.hdr"


def test_validated_recipe_round_trips_through_its_json():
    from datagen.recipe.models import parse_recipe

    recipe = load_recipe(ROOT / "scenes" / "tote.yaml")
    assert parse_recipe(recipe.model_dump(mode="json")) == recipe
