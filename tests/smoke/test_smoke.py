"""CI smoke: every recipe in scenes/ renders small (96x96; stereo recipes 160x128) at 4 spp and passes datagen's
own verify, then the independent checker when ../shared is present."""
import subprocess
import sys

import pytest
import yaml

from datagen.checks.verify import verify_scene
from datagen.recipe.models import load_recipe
from datagen.run.local import run_local
from datagen.scene_dir.writer import scene_dir

from helpers import ASSETS_REAL, GTCHECK, ROOT

RECIPES = sorted((ROOT / "scenes").glob("*.yaml"))


@pytest.mark.smoke
@pytest.mark.parametrize("path", RECIPES, ids=[p.stem for p in RECIPES])
def test_recipe_renders_and_passes_gtcheck(path, backend, catalog, tmp_path):
    env = (yaml.safe_load(path.read_text()).get("lighting") or {}).get("environment") or {}
    if env.get("type") == "hdri" and str(env.get("path", "")).startswith("../shared") and not (ASSETS_REAL / "hdri").is_dir():
        pytest.skip(f"{path.name} lights scenes with the shared HDRIs, absent in this checkout")
    raw = yaml.safe_load(path.read_text())
    model = str((raw.get("shelf") or {}).get("model", ""))
    if model.startswith("../shared") and not (ROOT / model).is_file():
        pytest.skip(f"{path.name} uses the shelf model {model}, absent in this checkout")
    stereo = bool((raw.get("camera") or {}).get("stereo"))
    # stereo: gtcheck's left/right agreement needs surfaces smooth over 2x2 pixels; a shelf's grazing compartment
    # walls are not at 96 px
    recipe = load_recipe(path).with_overrides(spp=4, resolution=(160, 128) if stereo else (96, 96))
    if recipe.objects.pool == ("origin:library",):
        pytest.skip(f"{path.name} draws from the user's imported library (test_real_assets.py renders it with real scans)")
    outcomes = run_local(recipe, catalog, 0, [0], tmp_path, {}, progress=False)
    assert outcomes[0].ok, outcomes[0].error
    scene = scene_dir(tmp_path, 0)
    # datagen's own checker runs whether or not ../shared is here
    findings = verify_scene(scene, catalog)
    assert not findings, "\n".join(map(str, findings))
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK} (../shared is absent in this checkout)")
    # SGBM on a 4-spp render matches its noise, which is no evidence either way: test_shelf.py checks rendered
    # stereo with SGBM on a clean textured wall, and make shelf-dataset's scenes pass gtcheck with it
    done = subprocess.run([sys.executable, str(GTCHECK), str(scene), "--no-sgbm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "SUMMARY PASS" in done.stdout
