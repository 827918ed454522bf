"""End to end on real renders (48x48, 4 spp): ids, determinism, physics, resume after a kill, rerender."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from datagen.geometry.objects import object_geometry
from datagen.geometry.overlap import MAX_PENETRATION, render_overlaps
from datagen.geometry.transforms import apply
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import SceneRejected, max_penetration, outside_container, settle
from datagen.run.local import run_local
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.writer import scene_dir

from helpers import ROOT, tiny_recipe

SEED = 11


@pytest.fixture(scope="module")
def batch(backend, catalog, tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    outcomes = run_local(tiny_recipe(), catalog, SEED, [0, 1, 2], out, {}, progress=False)
    assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    return out


def arrays(scene):
    view = scene / "cam0"
    return {"depth": read_exr(view / "depth.exr")["Z"], "normal": read_exr(view / "normal.exr")["Z"],
            **{m: read_png(view / f"{m}.png") for m in ("instance", "semantic", "material", "rgb")}}


def test_masks_match_scene_json(batch):
    for index in range(3):
        scene = scene_dir(batch, index)
        spec = json.loads((scene / "scene.json").read_text())
        a = arrays(scene)
        listed = {o["instance_id"]: o for o in spec["objects"]}
        present = set(np.unique(a["instance"]).tolist()) - {0}
        assert present <= set(listed), f"scene {index}: ids {present - set(listed)} not in scene.json"
        items = {i for i, o in listed.items() if o["role"] == "item"}
        assert items <= present, f"scene {index}: listed items {items - present} never seen from above the tote"
        for iid in present:
            mask = a["instance"] == iid
            assert (a["semantic"][mask] == listed[iid]["semantic_id"]).all()
            assert (a["material"][mask] == listed[iid]["material_class"]).all()
        assert ((a["depth"] > 0) == (a["material"] > 0)).all()   # the floor fills the view: everything is hit
        classes = json.loads((batch / "classes.json").read_text())
        assert set(np.unique(a["semantic"]).astype(str)) <= set(classes["semantic"])


def test_same_seed_same_bytes_and_order_independence(batch, catalog, tmp_path):
    """Scene 2 rendered alone in a fresh directory equals scene 2 of the batch, byte for byte."""
    outcomes = run_local(tiny_recipe(), catalog, SEED, [2], tmp_path, {}, progress=False)
    assert outcomes[0].ok
    alone, batched = scene_dir(tmp_path, 2), scene_dir(batch, 2)
    assert (alone / "scene.json").read_bytes() == (batched / "scene.json").read_bytes()
    a, b = arrays(alone), arrays(batched)
    for name in a:
        assert np.array_equal(a[name], b[name]), name


def test_different_index_or_seed_gives_a_different_layout(catalog):
    recipe = tiny_recipe()
    a = sample_scene(recipe, catalog, SEED, 0)
    assert a.objects != sample_scene(recipe, catalog, SEED, 1).objects
    assert a.objects != sample_scene(recipe, catalog, SEED + 1, 0).objects
    assert a.to_json() == sample_scene(recipe, catalog, SEED, 0).to_json()


def test_items_rest_inside_the_tote_without_interpenetrating(catalog):
    recipe = tiny_recipe()
    first_try = 0
    for index in range(6):
        for attempt in range(recipe.max_attempts):      # as the pipeline does: a rejected layout is redrawn
            try:
                spec = settle(sample_scene(recipe, catalog, 3, index, attempt), recipe.physics, catalog)
                first_try += attempt == 0
                break
            except SceneRejected:
                continue
        else:
            raise AssertionError(f"scene {index}: no accepted layout in {recipe.max_attempts} attempts")
        assert outside_container(spec, catalog, recipe.physics.containment_tolerance) == []
        assert max_penetration(spec, catalog) < 0.003, index   # 3 mm between PyBullet's hulls
        deep = [o for o in render_overlaps(spec, catalog) if o.depth > MAX_PENETRATION]
        assert not deep, (index, deep)                         # the render meshes: items, tote walls and floor
        tote = next(o for o in spec.objects if o.role == "container")
        to_tote = np.linalg.inv(np.asarray(tote.pose))          # origin: the inner floor's top face
        for item in spec.items():                               # nothing below the tote's floor, to 2 mm
            lowest = apply(to_tote @ np.asarray(item.pose), object_geometry(item, catalog).vertices)[:, 2].min()
            assert lowest > -MAX_PENETRATION, (index, item.asset_id, lowest)
    assert first_try >= 4


def test_rerender_reproduces_the_scene(batch, tmp_path):
    src = scene_dir(batch, 1) / "scene.json"
    subprocess.run([sys.executable, "-m", "datagen.cli", "rerender", str(src), "--out", str(tmp_path)],
                   check=True, cwd=ROOT, capture_output=True)
    again = scene_dir(tmp_path, 1)
    assert (again / "scene.json").read_bytes() == src.read_bytes()
    a, b = arrays(again), arrays(scene_dir(batch, 1))
    for name in ("depth", "normal", "instance", "semantic", "material"):
        assert np.array_equal(a[name], b[name]), name
    assert np.abs(a["rgb"].astype(int) - b["rgb"].astype(int)).max() <= 1   # same variant and spp


def test_killed_run_resumes_without_duplicates_or_partial_scenes(tmp_path):
    cmd = [sys.executable, "-m", "datagen.cli", "render", "--recipe", str(ROOT / "scenes" / "tote.yaml"),
           "--scenes", "4", "--out", str(tmp_path), "--spp", "2", "--resolution", "32x32", "--seed", "5",
           "--no-progress"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not scene_dir(tmp_path, 0).exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    scenes = tmp_path / "scenes"
    first = sorted(p.name for p in scenes.iterdir() if not p.name.startswith("."))
    assert first and len(first) < 4, first
    (scenes / ".tmp-000003-deadbeef").mkdir(exist_ok=True)   # what a kill mid-write leaves behind
    kept = {name: os.stat(scenes / name / "scene.json").st_mtime_ns for name in first}
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    names = sorted(p.name for p in scenes.iterdir())
    assert names == ["000000", "000001", "000002", "000003"]
    assert all((scenes / n / "scene.json").is_file() for n in names)
    assert {n: os.stat(scenes / n / "scene.json").st_mtime_ns for n in first} == kept   # not redone
    assert f"{4 - len(first)} scene(s) written" in done.stdout


def test_bad_recipe_fails_before_any_work(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((ROOT / "scenes" / "tote.yaml").read_text().replace("spp: 64", "spp: -1"))
    t0 = time.time()
    done = subprocess.run([sys.executable, "-m", "datagen.cli", "render", "--recipe", str(bad), "--scenes", "1",
                           "--out", str(tmp_path / "out")], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode != 0
    assert f"{bad}: render.spp: Input should be greater than 0" in done.stderr
    assert not (tmp_path / "out").exists()
    assert time.time() - t0 < 30


def test_dataset_readme_states_the_conventions(batch):
    text = (batch / "README.md").read_text()
    assert "planar z-depth" in text and "OpenCV" in text and "valid iff depth > 0" in text


def test_hdri_environment_renders(backend, catalog, tmp_path):
    from datagen.recipe.models import parse_recipe

    data = tiny_recipe().model_dump(mode="json")
    hdri = "bundled:studio_small_03_1k.hdr"    # shipped with datagen
    data["lighting"] = {"environment": {"type": "hdri", "path": hdri, "radiance": 1.0}, "sphere": None}
    recipe = parse_recipe(data)
    outcome = run_local(recipe, catalog, 0, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error
    rgb = read_png(scene_dir(tmp_path, 0) / "cam0" / "rgb.png")
    assert 10 < rgb.mean() < 250          # lit by the HDRI alone: neither black nor blown out


def test_resuming_with_another_recipe_or_seed_is_refused(batch, catalog):
    from datagen.run.local import DatasetMismatch

    with pytest.raises(DatasetMismatch, match="another recipe or seed"):
        run_local(tiny_recipe(), catalog, SEED + 1, [0], batch, {}, progress=False)
    with pytest.raises(DatasetMismatch, match="another recipe or seed"):
        run_local(tiny_recipe().with_overrides(spp=5), catalog, SEED, [0], batch, {}, progress=False)


def test_incomplete_dirs_are_replaced_and_live_temps_kept(backend, catalog, tmp_path):
    scenes = tmp_path / "scenes"
    (scenes / "000000").mkdir(parents=True)                     # no scene.json: not complete
    live = scenes / f".tmp-000001-{os.getppid()}-abcd"          # another live process is writing it
    dead = scenes / ".tmp-000002-999999999-abcd"                # its writer is gone
    live.mkdir()
    dead.mkdir()
    outcome = run_local(tiny_recipe(), catalog, SEED, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok and not outcome.skipped
    assert (scenes / "000000" / "scene.json").is_file()
    assert live.exists() and not dead.exists()


def test_foreign_class_table_is_refused_before_rendering(catalog, tmp_path):
    from datagen.run.local import DatasetMismatch

    (tmp_path / "classes.json").write_text('{"semantic": {"0": "background", "1": "cat"}, "material": {}}')
    with pytest.raises(DatasetMismatch, match="different class table"):
        run_local(tiny_recipe(), catalog, SEED, [0], tmp_path, {}, progress=False)
    assert not (tmp_path / "scenes").exists()


def test_environment_radiance_zero_renders_with_the_sphere_light_only(backend, catalog, tmp_path):
    from datagen.recipe.models import parse_recipe

    data = tiny_recipe().model_dump(mode="json")
    data["lighting"]["environment"] = {"type": "constant", "radiance": 0.0}
    outcome = run_local(parse_recipe(data), catalog, 0, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error


def test_preview_tiles_show_the_scene_arrays(batch):
    from PIL import Image

    from datagen.checks.preview import write_previews

    paths = write_previews(batch)
    assert [p.name for p in paths] == ["000000.png", "000001.png", "000002.png"]
    sheet = np.asarray(Image.open(paths[0]).convert("RGB"))
    a = arrays(scene_dir(batch, 0))
    h, w = a["instance"].shape
    scale = sheet.shape[0] // h
    assert sheet.shape == (h * scale, 4 * w * scale, 3)
    instance_tile = sheet[::scale, 2 * w * scale::scale][:, :w]
    lit = instance_tile.any(axis=-1)
    assert (lit[4:] == (a["instance"] > 0)[4:]).all()   # top rows carry the tile's text label
