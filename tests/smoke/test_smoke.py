"""CI smoke: every recipe in scenes/ renders small (96x96; stereo recipes 160x128) at 4 spp on a fresh clone and
passes datagen's own `verify` (tote_scans.yaml with a library of two meshes imported as a user would); the
independent checker in the optional test material checks it too when present."""
import subprocess
import sys

import pytest
import trimesh
import yaml
from click.testing import CliRunner

from datagen.assets import load_catalog
from datagen.checks.verify import verify_scene
from datagen.cli.main import main
from datagen.recipe.models import load_recipe
from datagen.recipe.resources import resolve
from datagen.render.recast import scene_recaster
from datagen.run.local import run_local
from datagen.scene_dir.writer import scene_dir

from helpers import GTCHECK, ROOT, render_recipes

RECIPES = render_recipes()


@pytest.fixture(scope="module")
def scans_catalog(tmp_path_factory):
    """A user's library of two textured meshes (pybullet's duck and teddy, scaled to 12-14 cm), imported with the
    command a user runs: what scenes/tote_scans.yaml draws from on a clone with no scans of its own."""
    meshes = tmp_path_factory.mktemp("scans")
    for source, name, size in (("duck.obj", "duck", 0.12), ("teddy2_VHACD_CHs.obj", "teddy", 0.14)):
        mesh = trimesh.load(resolve(f"pybullet_data:{source}"), force="mesh")
        mesh.apply_scale(size / max(mesh.extents))
        (meshes / name).mkdir()
        mesh.export(meshes / name / f"{name}.obj")      # with its material and texture beside it
    library = tmp_path_factory.mktemp("scans-library")
    done = CliRunner().invoke(main, ["assets", "import", str(meshes), "--library", str(library), "--units", "m",
                                     "--collision", "hull", "--license", "zlib (pybullet_data)"])
    assert done.exit_code == 0 and "2 of 2 imported" in done.output, done.output
    return load_catalog(library)


@pytest.fixture(scope="module")
def rendered(backend, catalog, scans_catalog, tmp_path_factory):
    """Recipe path -> (its scene 0, rendered once for both checks; the catalog it drew from)."""
    scenes = {}

    def render(path):
        if path not in scenes:
            stereo = bool((yaml.safe_load(path.read_text()).get("camera") or {}).get("stereo"))
            # stereo: gtcheck's left/right agreement needs surfaces smooth over 2x2 pixels; a shelf's grazing
            # compartment walls are not at 96 px
            recipe = load_recipe(path).with_overrides(spp=4, resolution=(160, 128) if stereo else (96, 96))
            drawn_from = scans_catalog if recipe.objects.pool == ("origin:library",) else catalog
            out = tmp_path_factory.mktemp(path.stem)
            outcomes = run_local(recipe, drawn_from, 0, [0], out, {}, progress=False)
            assert outcomes[0].ok, outcomes[0].error
            scenes[path] = scene_dir(out, 0), drawn_from
        return scenes[path]

    return render


@pytest.mark.smoke
@pytest.mark.parametrize("path", RECIPES, ids=[p.stem for p in RECIPES])
def test_recipe_renders_and_passes_verify(path, rendered):
    scene, drawn_from = rendered(path)
    findings = verify_scene(scene, drawn_from, scene_recaster(drawn_from))   # what `datagen verify` runs
    assert not findings, "\n".join(map(str, findings))


@pytest.mark.smoke
@pytest.mark.parametrize("path", RECIPES, ids=[p.stem for p in RECIPES])
def test_recipe_passes_the_independent_checker(path, rendered):
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK} (optional test material, absent here)")
    # SGBM on a 4-spp render matches its noise, which is no evidence either way: test_shelf.py checks rendered
    # stereo with SGBM on a clean textured wall, and make shelf-dataset's scenes pass gtcheck with it
    done = subprocess.run([sys.executable, str(GTCHECK), str(rendered(path)[0]), "--no-sgbm"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "SUMMARY PASS" in done.stdout
