"""Asset import: broken real-world inputs come out clean, in metres, z up, cached, and render as they should."""

import json

import numpy as np
from click.testing import CliRunner

from datagen.assets import load_catalog
from datagen.assets.check import check_library
from datagen.assets.entry import ImportOptions
from datagen.assets.importer import import_file
from datagen.cli.main import main

import asset_fixtures as fx

FAST = ImportOptions(collision_quality="fast")


def test_unusable_files_are_refused_by_name_and_the_batch_goes_on(tmp_path):
    (tmp_path / "empty.obj").write_text("# nothing\nv 0 0 0\nv 1 0 0\n")
    (tmp_path / "garbage.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 99\nend_header\n\x00")
    good = fx.stl_cylinder(tmp_path)
    lib = tmp_path / "lib"
    result = CliRunner().invoke(main, ["assets", "import", str(tmp_path / "empty.obj"), str(tmp_path / "garbage.ply"),
                                       str(good), "--library", str(lib), "--collision", "hull"])
    assert result.exit_code == 1
    assert f"FAILED {tmp_path / 'empty.obj'}" in result.output and f"FAILED {tmp_path / 'garbage.ply'}" in result.output
    assert "1 of 3 imported" in result.output and (lib / "can" / "asset.json").is_file()
    assert not [p for p in lib.iterdir() if p.name.startswith(".")]    # no temp folders left behind


def test_each_material_texture_shows_on_its_own_faces(backend, tmp_path):
    """Render the two-material plane from above: the left half is red, the right half green."""
    from datagen.geometry.transforms import rigid
    from datagen.materials.looks import asset_material
    from datagen.render.groundtruth import cast
    from datagen.render.load import load, render_rgb
    from datagen.scene_dir.imageio import to_srgb8
    from datagen.spec.models import ObjectSpec, matrix

    from scenes_for_tests import analytic_spec, camera

    lib = tmp_path / "lib"
    e = import_file(fx.two_material_plane(tmp_path), FAST, lib).entry
    catalog = load_catalog(lib)
    plane = ObjectSpec(instance_id=1, asset_id="plane", category="plane", semantic_id=catalog.semantic_id("plane"),
                       material_class=1, asset_key=e.import_key, pose=matrix(rigid(None, (0.0, 0.0, 0.05))),
                       material=asset_material(np.random.default_rng(0), has_appearance=True, default_class=1))
    cam = camera(eye=(0.0, 0.0, 0.35), target=(0.0, 0.0, 0.0), width=64, height=32, fov=40.0)
    spec = analytic_spec([cam], objects=[plane], spp=8)
    loaded = load(spec, catalog)
    rgb = to_srgb8(render_rgb(loaded, 0), 1.0).astype(int)
    gt = cast(loaded, cam)
    on = gt.instance == 1
    assert on.mean() > 0.5
    left, right = on.copy(), on.copy()
    left[:, 28:] = False
    right[:, :36] = False
    assert (rgb[left][:, 0] > rgb[left][:, 1] + 60).mean() > 0.95     # red texture on the red material's faces
    assert (rgb[right][:, 1] > rgb[right][:, 0] + 60).mean() > 0.95


def test_check_finds_a_damaged_entry(tmp_path):
    lib = tmp_path / "lib"
    import_file(fx.stl_cylinder(tmp_path), ImportOptions(collision="hull"), lib)
    assert check_library(lib) == {"can": []}
    assert CliRunner().invoke(main, ["assets", "check", "--library", str(lib)]).exit_code == 0
    entry = json.loads((lib / "can" / "asset.json").read_text())
    entry["parts"][0]["triangles"] += 1
    (lib / "can" / "asset.json").write_text(json.dumps(entry))
    result = CliRunner().invoke(main, ["assets", "check", "--library", str(lib)])
    assert result.exit_code == 1 and "parts[0].triangles" in result.output
    (lib / "can" / "render.npz").write_bytes(b"broken")
    assert "unreadable" in " ".join(check_library(lib)["can"])


