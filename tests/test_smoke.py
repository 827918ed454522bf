"""CI smoke: every recipe in scenes/ renders small (96x96; stereo recipes 160x128) at 4 spp on a fresh clone and
passes datagen's own `verify`; the independent checker in the optional test material checks it too when present."""
import subprocess
import sys

import pytest
import yaml

from datagen.executors import run_local
from datagen.recipe import load_recipe
from datagen.verify import verify_scene
from datagen.writers.scene_dir import scene_dir

from conftest import GTCHECK, ROOT

RECIPES = sorted((ROOT / "scenes").glob("*.yaml"))


@pytest.fixture(scope="module")
def rendered(backend, catalog, tmp_path_factory):
    """Recipe path -> its scene 0, rendered once for both checks."""
    scenes = {}

    def render(path):
        if path not in scenes:
            stereo = bool((yaml.safe_load(path.read_text()).get("camera") or {}).get("stereo"))
            # stereo: gtcheck's left/right agreement needs surfaces smooth over 2x2 pixels; a shelf's grazing
            # compartment walls are not at 96 px
            recipe = load_recipe(path).with_overrides(spp=4, resolution=(160, 128) if stereo else (96, 96))
            if recipe.objects.pool == ("origin:library",):
                pytest.skip(f"{path.name} draws from the user's imported library (test_real_assets.py renders it "
                            "with real scans)")
            out = tmp_path_factory.mktemp(path.stem)
            outcomes = run_local(recipe, catalog, 0, [0], out, {}, progress=False)
            assert outcomes[0].ok, outcomes[0].error
            scenes[path] = scene_dir(out, 0)
        return scenes[path]

    return render


@pytest.mark.smoke
@pytest.mark.parametrize("path", RECIPES, ids=[p.stem for p in RECIPES])
def test_recipe_renders_and_passes_verify(path, rendered, catalog):
    findings = verify_scene(rendered(path), catalog)
    assert not findings, "\n".join(map(str, findings))


@pytest.mark.smoke
@pytest.mark.parametrize("path", RECIPES, ids=[p.stem for p in RECIPES])
def test_recipe_passes_the_independent_checker(path, rendered):
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK} (optional test material, absent here)")
    # SGBM on a 4-spp render matches its noise, which is no evidence either way: test_shelf.py checks rendered
    # stereo with SGBM on a clean textured wall, and make shelf-dataset's scenes pass gtcheck with it
    done = subprocess.run([sys.executable, str(GTCHECK), str(rendered(path)), "--no-sgbm"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "SUMMARY PASS" in done.stdout
