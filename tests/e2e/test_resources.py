"""Recipe resources on a fresh clone: bundled HDRIs (with their licence record), the user's HDRI library,
pybullet_data paths, one clear line when something is missing, and no product file that needs the test material."""
import hashlib
import json
import re
import subprocess

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from datagen.cli.main import main
from datagen.layouts.lighting import sample_environment
from datagen.run.pipeline import generate_scene
from datagen.recipe.models import RecipeError, load_recipe, parse_recipe
from datagen.recipe.resources import BUNDLED_HDRI_DIR, HDRI_LIBRARY_ENV, ResourceError, hdri_files, resolve

from helpers import ROOT, render_recipes, tiny_recipe

BUNDLED = sorted(p.name for p in BUNDLED_HDRI_DIR.glob("*.hdr"))


def test_bundled_hdris_are_listed_with_licence_and_checksum():
    readme = (BUNDLED_HDRI_DIR / "README.md").read_text()
    assert len(BUNDLED) == 3
    for name in BUNDLED:
        digest = hashlib.sha256((BUNDLED_HDRI_DIR / name).read_bytes()).hexdigest()
        row = next((line for line in readme.splitlines() if line.startswith(f"| {name} |")), None)
        assert row is not None, f"{name} has no row in assets/hdri/README.md"
        assert "CC0-1.0" in row and digest in row, row
    assert sum((BUNDLED_HDRI_DIR / n).stat().st_size for n in BUNDLED) < 6e6    # a few MB in the repository


def test_library_form_is_the_bundled_set_without_a_library(monkeypatch):
    monkeypatch.delenv(HDRI_LIBRARY_ENV, raising=False)
    assert hdri_files("library:*") == [f"bundled:{n}" for n in BUNDLED] == hdri_files("bundled:*")
    assert hdri_files("bundled:studio*") == ["bundled:studio_small_03_1k.hdr"]
    assert resolve("bundled:studio_small_03_1k.hdr") == BUNDLED_HDRI_DIR / "studio_small_03_1k.hdr"


def test_library_form_draws_from_the_users_library(monkeypatch, tmp_path):
    (tmp_path / "indoor").mkdir()
    for name in ("indoor/b.hdr", "a.exr", "notes.txt", "indoor/c.HDR"):
        (tmp_path / name).write_bytes(b"x")
    monkeypatch.setenv(HDRI_LIBRARY_ENV, str(tmp_path))
    assert hdri_files("library:*") == ["library:a.exr", "library:indoor/b.hdr", "library:indoor/c.HDR"]
    assert hdri_files("library:indoor/*") == ["library:indoor/b.hdr", "library:indoor/c.HDR"]
    assert resolve("library:indoor/b.hdr") == tmp_path / "indoor" / "b.hdr"
    assert hdri_files("bundled:*") == [f"bundled:{n}" for n in BUNDLED]    # the bundled set stays reachable


def _with_env(tmp_path, path):
    data = yaml.safe_load((ROOT / "scenes" / "tote_hdri.yaml").read_text())
    data["lighting"]["environment"]["path"] = path
    recipe = tmp_path / "recipe.yaml"
    recipe.write_text(yaml.safe_dump(data))
    return recipe


@pytest.mark.parametrize("path", ["library:*", "library:nothing*", "no/such/folder"])
def test_missing_hdris_fail_at_validation_with_one_line(monkeypatch, tmp_path, path):
    empty = tmp_path / "empty-library"
    empty.mkdir()
    monkeypatch.setenv(HDRI_LIBRARY_ENV, str(empty))
    recipe = _with_env(tmp_path, path)
    with pytest.raises(RecipeError) as e:
        load_recipe(recipe)
    message = str(e.value)
    assert message.startswith(f"{recipe}: lighting.environment.path: no HDRI at {path!r}") and "\n" not in message


def test_an_hdri_folder_emptied_at_run_time_is_one_clear_failure(monkeypatch, tmp_path, catalog):
    folder = tmp_path / "hdri"
    folder.mkdir()
    data = tiny_recipe().model_dump(mode="json")
    data["lighting"] = {"environment": {"type": "hdri", "path": str(folder)}, "sphere": None}
    recipe = parse_recipe(data)                 # built in code: load_recipe's check never saw the folder
    with pytest.raises(ResourceError, match="lighting.environment.path: no HDRI at"):
        sample_environment(recipe.lighting.environment, np.random.default_rng(0))
    outcome = generate_scene(recipe, catalog, 0, 0, tmp_path / "out")
    assert not outcome.ok and outcome.attempts == 1, outcome      # not retried: another draw cannot help
    assert "ResourceError: lighting.environment.path: no HDRI at" in outcome.error
    assert not (tmp_path / "out" / "scenes").exists() or not any((tmp_path / "out" / "scenes").iterdir())


def test_pybullet_data_paths_name_the_wheels_own_files(tmp_path):
    assert resolve("pybullet_data:kiva_shelf/model.sdf").is_file()
    recipe = load_recipe(ROOT / "scenes" / "shelf_kiva.yaml")
    assert recipe.shelf.model == "pybullet_data:kiva_shelf/model.sdf"     # kept as written: no checkout path
    data = yaml.safe_load((ROOT / "scenes" / "shelf_kiva.yaml").read_text())
    data["shelf"]["model"] = "pybullet_data:kiva_shelf/nope.sdf"
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(RecipeError, match=r"r\.yaml: shelf\.model: no SDF file at 'pybullet_data:kiva_shelf/nope"):
        load_recipe(tmp_path / "r.yaml")


def test_every_shipped_recipe_validates_anywhere(monkeypatch, tmp_path):
    """From another working directory, with no HDRI library: nothing a recipe names lies outside the clone."""
    monkeypatch.delenv(HDRI_LIBRARY_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    for path in render_recipes():
        load_recipe(path)


@pytest.mark.slow
def test_render_with_no_options_renders_the_default_recipe_into_out(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    done = CliRunner().invoke(main, ["render", "--scenes", "1", "--spp", "1", "--resolution", "16x16", "--workers",
                                     "1", "--no-progress"])
    assert done.exit_code == 0, done.output
    first = done.output.splitlines()[0]
    assert re.fullmatch(r"rendering 1 scene\(s\) of .*scenes/tote\.yaml into out/tote/", first), first
    scene = json.loads((tmp_path / "out" / "tote" / "scenes" / "000000" / "scene.json").read_text())
    assert scene["recipe_name"] == "tote" and scene["scene_index"] == 0 and scene["views"] == ["cam0"]


def test_no_product_file_names_the_test_material():
    """Only tests may use the developers' optional test material (they skip when it is absent)."""
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    offenders = [f for f in tracked if not f.startswith("tests/") and (ROOT / f).is_file()
                 and (ROOT / f).suffix not in (".hdr", ".png", ".exr") and "../shared" in (ROOT / f).read_text()]
    assert offenders == [], offenders


def test_a_recipe_of_library_scans_says_to_import_them_first(tmp_path):
    from datagen.assets import AssetError, load_catalog

    with pytest.raises(AssetError, match=r"objects\.pool\[0\]: no asset matches 'origin:library': the asset library "
                                         r".* holds no asset yet; import scans into it first"):
        load_catalog(tmp_path).resolve_pool(("origin:library",))
