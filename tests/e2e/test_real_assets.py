"""The real scans in ../shared/assets-real: they import with one command, pass `assets check`, settle in a tote
and render with their textures visible."""
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from datagen.assets import load_catalog
from datagen.cli.main import main
from datagen.physics.settle import max_penetration
from datagen.recipe.models import load_recipe
from datagen.run.local import run_local
from datagen.scene_dir.imageio import read_png
from datagen.scene_dir.writer import scene_dir
from datagen.spec.models import SceneSpec

from helpers import ASSETS_REAL, GTCHECK, ROOT

# one of each kind of trouble: NaN normal, off-centre origin, concave, 4096 px texture, open multi-material scan
ROWS = ("ycb_tuna_fish_can", "ycb_sugar_box", "ycb_power_drill", "ycb_mustard_bottle", "ycbv_YcbBanana",
        "arc2017_white_facecloth")


@pytest.fixture(scope="module")
def real_library(tmp_path_factory):
    manifest = ASSETS_REAL / "MANIFEST.tsv"
    if not manifest.is_file():
        pytest.skip(f"real scans not found at {ASSETS_REAL} (../shared/assets-real is absent)")
    lines = manifest.read_text().splitlines()
    subset = tmp_path_factory.mktemp("manifest") / "subset.tsv"
    header = lines[0].split("\t")
    rows = [line for line in lines[1:] if line.split("\t")[0] in ROWS]
    # the subset table lives elsewhere: make its paths absolute
    col = header.index("local_path")
    fixed = []
    for line in rows:
        cells = line.split("\t")
        cells[col] = str(ASSETS_REAL / cells[col])
        fixed.append("\t".join(cells))
    subset.write_text("\n".join([lines[0], *fixed]) + "\n")
    lib = tmp_path_factory.mktemp("real-library")
    result = CliRunner().invoke(main, ["assets", "import", "--manifest", str(subset), "--library", str(lib),
                                       "--collision-quality", "fast"])
    assert result.exit_code == 0, result.output
    assert f"{len(ROWS)} of {len(ROWS)} imported" in result.output
    return lib


def test_real_scans_import_and_check(real_library):
    result = CliRunner().invoke(main, ["assets", "check", "--library", str(real_library)])
    assert result.exit_code == 0, result.output
    catalog = load_catalog(real_library)
    tuna = catalog.stored("ycb_tuna_fish_can")
    assert all(np.isfinite(p.normals).all() for p in tuna.parts)
    assert np.allclose(tuna.entry.dimensions, (0.0856, 0.0855, 0.0335), atol=2e-3)    # metres, as in MANIFEST.tsv
    sugar = catalog.stored("ycb_sugar_box").entry
    assert np.abs(np.asarray(sugar.source_to_asset)[:3, 3]).max() > 0.05                # origin was off-centre
    banana = catalog.stored("ycbv_ycbbanana").entry
    assert banana.parts[0].texture_size == (2048, 2048) and any("downscaled" in f for f in banana.flags)
    cloth = catalog.stored("arc2017_white_facecloth").entry
    assert len([p for p in cloth.parts if p.texture]) >= 3                                # one texture per material kept
    assert catalog.stored("ycb_power_drill").entry.collision_hulls > 1
    assert catalog.stored("ycb_tuna_fish_can").entry.category == "can"
    assert catalog.stored("ycb_tuna_fish_can").entry.default_material_class == 2        # "shiny metal" -> specular


def test_tote_of_real_scans_settles_and_renders_with_textures(real_library, backend, tmp_path):
    catalog = load_catalog(real_library)
    recipe = load_recipe(ROOT / "scenes" / "tote_scans.yaml").with_overrides(spp=8, resolution=(128, 128))
    outcome = run_local(recipe, catalog, 0, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error
    scene = scene_dir(tmp_path, 0)
    spec = SceneSpec.from_json((scene / "scene.json").read_text())
    assert max_penetration(spec, catalog) < 0.003
    rgb = np.asarray(Image.open(scene / "cam0" / "rgb.png")).astype(float)
    instance = read_png(scene / "cam0" / "instance.png")
    textured = 0
    for obj in spec.items():
        mask = instance == obj.instance_id
        if mask.sum() < 30:
            continue
        stored = catalog.stored(obj.asset_id)
        tex = [np.asarray(Image.open(f).convert("RGB")).reshape(-1, 3).mean(axis=0) for f in stored.texture_files if f]
        seen = rgb[mask].mean(axis=0)
        # the texture's colour shows: rendered mean colour points the same way as the texture's mean colour
        cos = seen @ tex[0] / (np.linalg.norm(seen) * np.linalg.norm(tex[0]))
        assert cos > 0.9, (obj.asset_id, seen, tex[0])
        assert rgb[mask].std(axis=0).max() > 8      # printed detail, not a flat colour
        textured += 1
    assert textured >= 2
    if GTCHECK.is_file():
        done = subprocess.run([sys.executable, str(GTCHECK), str(scene)], capture_output=True, text=True)
        assert "SUMMARY PASS" in done.stdout, done.stdout
