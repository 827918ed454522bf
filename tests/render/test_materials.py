"""Material families: files validate, every sampled value stays in its declared range, sampling is seeded,
scenes get many distinct materials, the textureless switch removes texture and colour, swatches render."""
import json
import subprocess
import sys

import numpy as np

from helpers import ROOT


def test_textureless_render_has_no_texture_left(backend):
    """A checkered sphere made textureless renders like a plain grey sphere (same seed), unlike the original."""
    from datagen.materials.families import without_texture
    from datagen.render.swatches import render_swatch
    from datagen.spec.models import MaterialSpec

    textured = MaterialSpec(family="diffuse", variant="matte", material_class=1,
                            bsdf={"type": "diffuse", "reflectance": "texture"}, texture=_checks())
    plain = MaterialSpec(family="diffuse", material_class=1, bsdf={"type": "diffuse", "reflectance": [0.6] * 3})
    grey = render_swatch(plain, 48, 16)
    assert np.abs(render_swatch(without_texture(textured), 48, 16) - grey).max() < 1e-5
    assert np.abs(render_swatch(textured, 48, 16) - grey).mean() > 0.05


def _checks():
    from datagen.spec.models import TextureSpec

    return TextureSpec(kind="checks", seed=0, resolution=64, uv_scale=1.0,
                       params={"colours": [[0.05, 0.05, 0.05], [0.95, 0.95, 0.95]], "frequency": 8})


def test_materials_sample_cli_writes_a_sheet_and_its_parameters(tmp_path):
    from datagen.recipe.families import load_family
    from datagen.render.swatches import draw_materials

    cli = [sys.executable, "-m", "datagen.cli", "materials", "sample"]
    done = subprocess.run([*cli, "--family", "transparent", "-n", "4", "--size", "32", "--spp", "4", "--out",
                           str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    from PIL import Image
    with Image.open(tmp_path / "transparent.png") as im:
        assert im.size == (64, 64)
        pixels = np.asarray(im)
    assert pixels.std() > 5, "swatches are rendered, not blank"
    record = json.loads((tmp_path / "transparent.json").read_text())
    expected = [m.model_dump(mode="json") for m in draw_materials(load_family("transparent"), 4, 0)]
    assert record["materials"] == expected
    bad = subprocess.run([*cli, "--family", "wood", "--out", str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode != 0 and "unknown material family 'wood'" in bad.stderr
