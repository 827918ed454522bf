"""Ground-truth extras (depth_back, sensor-like depth, point clouds, stats) and `datagen verify`, which passes on
fresh data (single view, six views, a stereo shelf) and names the failure on deliberately corrupted copies."""
import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

from datagen.recipe.models import parse_recipe
from datagen.render.groundtruth import cast
from datagen.render.load import load
from datagen.render.sensor_depth import add_noise
from datagen.run.local import run_local
from datagen.run.pipeline import render_spec
from datagen.scene_dir.imageio import read_exr, read_png, write_depth, write_png
from datagen.spec.models import ActiveStereoSpec, NoiseSpec, SensorSpec

from helpers import ROOT
from scenes_for_tests import analytic_spec, box, camera, sphere

TOP = camera(eye=(0.02, 0.01, 0.6), target=(0.0, 0.0, 0.0), width=64, height=48)


def recipe(name, **changes):
    data = yaml.safe_load((ROOT / "scenes" / f"{name}.yaml").read_text())
    data["lighting"]["environment"] = {"type": "studio", "radiance": 0.8}
    data["camera"]["resolution"] = [96, 96]
    data["render"]["spp"] = 4
    for key, value in changes.items():
        data.setdefault(key, {}).update(value)
    return parse_recipe(data, f"{name}.yaml (test)")


@pytest.fixture(scope="module")
def datasets(backend, catalog, tmp_path_factory):
    root = tmp_path_factory.mktemp("verify")
    tote = recipe("tote", render={"depth_back": True}, sensor_depth={"noise": {}})
    mvs = recipe("tote_mvs")
    shelf = recipe("shelf", camera={"resolution": [64, 48]})     # a stereo pair; two static shelf parts
    for name, r in (("tote", tote), ("mvs", mvs), ("shelf", shelf)):
        outcomes = run_local(r, catalog, 0, [0, 1], root / name, {}, progress=False)
        assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    return root


def verify(path, *extra):
    return subprocess.run([sys.executable, "-m", "datagen.cli", "verify", str(path), *extra],
                          capture_output=True, text=True, cwd=ROOT)


def copy(datasets, name, tmp_path):
    shutil.copytree(datasets / name, tmp_path / name, symlinks=True)
    return tmp_path / name / "scenes" / "000000"


def test_depth_back_is_the_analytic_exit_of_spheres_and_boxes(backend, catalog):
    from datagen.geometry.cameras import pixel_rays

    ball_c, ball_r = np.array([0.05, 0.0, 0.06]), 0.06
    box_c, box_h = np.array([-0.08, 0.02, 0.04]), np.array([0.025, 0.03, 0.04])   # resting on the floor
    spec = analytic_spec([TOP], objects=[sphere(1, tuple(ball_c), ball_r), box(2, tuple(box_c), tuple(2 * box_h))])
    gt = cast(load(spec, catalog), TOP, depth_back=True)
    o, d = pixel_rays(np.asarray(TOP.K), np.asarray(TOP.world_to_camera), TOP.width, TOP.height)   # camera z of d = 1
    oc = o - ball_c
    b, c = 2 * d @ oc, oc @ oc - ball_r ** 2
    far_ball = (-b + np.sqrt(np.maximum(b * b - 4 * (d * d).sum(1) * c, 0))) / (2 * (d * d).sum(1))
    with np.errstate(divide="ignore"):
        t1, t2 = (box_c - box_h - o) / d, (box_c + box_h - o) / d
    far_box = np.maximum(t1, t2).min(1)
    back = gt.depth_back.ravel()
    on_ball, on_box = gt.instance.ravel() == 1, gt.instance.ravel() == 2
    assert on_ball.sum() > 100 and on_box.sum() > 40
    assert np.abs(back[on_ball] - far_ball[on_ball]).max() < 1e-4
    assert np.abs(back[on_box] - far_box[on_box]).max() < 1e-4, "the exit through the floor contact is found"
    floor = gt.instance.ravel() == 0
    assert np.array_equal(back[floor], gt.depth.ravel()[floor]), "an open plane has zero object depth"


def test_written_object_depth_and_point_cloud(datasets, tmp_path):
    import trimesh

    from datagen.exporters.pointcloud import export_pointclouds

    view = datasets / "tote" / "scenes" / "000000" / "cam0"
    depth, back = read_exr(view / "depth.exr")["Z"], read_exr(view / "depth_back.exr")["Z"]
    assert np.array_equal(read_exr(view / "object_depth.exr")["Z"], back - depth)
    inst = read_png(view / "instance.png")
    assert (back - depth)[inst > 0].max() > 0.02 and (back - depth)[inst == 0].max() == 0
    path = export_pointclouds(datasets / "tote", tmp_path)[0]
    data = trimesh.load(path, process=False).metadata["_ply_raw"]["vertex"]["data"]
    visible = data["visible"] == 1
    assert visible.sum() == (depth > 0).sum()
    assert (~visible).sum() == ((back > depth + 1e-6) & (depth > 0)).sum()
    floor = visible & (data["instance"] == 0) & (data["semantic"] == 1)
    assert np.abs(data["z"][floor]).max() < 1e-4, "floor points lie on z = 0 in the world frame"


def test_active_stereo_leaves_holes_on_glass_not_on_matte_surfaces(backend, catalog):
    from datagen.spec.models import MaterialSpec

    cam = camera(eye=(0.0, 0.0, 0.7), target=(0.0, 0.0, 0.0), width=160, height=120)
    glass = MaterialSpec(family="transparent", material_class=3, bsdf={"type": "dielectric", "int_ior": 1.5})
    ball = sphere(1, (0.05, 0.0, 0.07), 0.07, material_class=3).model_copy(update={"material": glass})
    spec = analytic_spec([cam], objects=[ball, box(2, (-0.09, 0.0, 0.04), (0.06, 0.08, 0.08))], spp=4)
    stereo = ActiveStereoSpec(baseline=0.05, spp=8, dot_density=0.1, dot_resolution=640, projector_power=4.0,
                              projector_fov_deg=70.0, ambient=0.03, block_size=5, min_depth=0.4)
    spec = spec.model_copy(update={"sensor": SensorSpec(seed=3, active_stereo=stereo)})
    view = render_spec(spec, catalog).views[0]
    sensor, gt = view.sensor.depth, view.gt.depth
    left = np.zeros_like(gt, dtype=bool)
    left[:, :int(np.ceil(cam.K[0][0] * 0.05 / 0.4 / 16) * 16)] = True    # SGBM cannot match the left margin
    glass_px = (view.gt.instance == 1) & ~left
    matte_px = (view.gt.material == 1) & ~left
    # what a real sensor does on glass: no depth, or the depth of what the refracted dots land on
    failed = lambda sel: (sel & ((sensor <= 0) | (np.abs(sensor - gt) > 0.05 * gt))).sum() / sel.sum()
    assert failed(glass_px) > 0.6 and failed(matte_px) < 0.4, (failed(glass_px), failed(matte_px))   # 0.80, 0.29
    ok = matte_px & (sensor > 0)
    assert np.median(np.abs(sensor[ok] - gt[ok]) / gt[ok]) < 0.03     # ~0.25 px of a 12 px disparity
    assert view.sensor.ir_left.dtype == np.uint8 and view.sensor.ir_left.std() > 10


def test_noise_model_follows_its_parameters():
    depth = np.full((200, 200), 1.5, dtype=np.float32)
    depth[:, 100:] = 0.8                                     # one vertical depth edge
    noisy = add_noise(depth, NoiseSpec(sigma_per_m2=0.002, edge_dropout=1.0, edge_px=1, dropout=0.0),
                      np.random.default_rng(0))
    far = noisy[:, 10:90]
    assert abs(np.std(far - 1.5) - 0.002 * 1.5 ** 2) < 0.0005
    assert (noisy[:, 98:102] == 0).all() and (noisy[:, :97] > 0).all() and (noisy[:, 103:] > 0).all()


def test_verify_passes_on_fresh_data_of_every_kind(datasets):
    for name in ("tote", "mvs", "shelf"):
        done = verify(datasets / name)
        assert done.returncode == 0, done.stdout + done.stderr
        assert "2 scene(s) verified, 0 failed" in done.stdout


def test_verify_catches_shifted_depth(datasets, tmp_path):
    scene = copy(datasets, "mvs", tmp_path)
    depth = read_exr(scene / "view1" / "depth.exr")["Z"]
    write_depth(scene / "view1" / "depth.exr", np.where(depth > 0, depth + 0.01, 0).astype(np.float32))
    done = verify(tmp_path / "mvs")
    assert done.returncode == 1 and "FAIL 000000/view1 multiview: into view" in done.stdout, done.stdout


def test_verify_catches_swapped_masks(datasets, tmp_path):
    scene = copy(datasets, "tote", tmp_path)
    inst, sem = read_png(scene / "cam0" / "instance.png"), read_png(scene / "cam0" / "semantic.png")
    write_png(scene / "cam0" / "instance.png", sem)
    write_png(scene / "cam0" / "semantic.png", inst)
    done = verify(tmp_path / "tote", "--no-physics")
    assert done.returncode == 1 and "FAIL 000000/cam0 ids:" in done.stdout, done.stdout


def test_verify_catches_two_shelf_parts_swapped_in_one_view(datasets, tmp_path):
    """Two static shelf parts of one class and material (the bins and a lip label, say): swapping their ids in one
    view keeps every per-view rule, and only the checks against the other view and against the geometry see it."""
    scene = copy(datasets, "shelf", tmp_path)
    spec = json.loads((scene / "scene.json").read_text())
    inst = read_png(scene / "left" / "instance.png")
    # the two largest shelf parts (bins, frame, lip labels) that share a material class
    by_class = {}
    for o in spec["objects"]:
        if o["category"] == "shelf":
            by_class.setdefault(o["material_class"], []).append(o["instance_id"])
    pairs = [sorted(ids, key=lambda i: -(inst == i).sum())[:2] for ids in by_class.values() if len(ids) > 1]
    a, b = max(pairs, key=lambda p: min((inst == i).sum() for i in p))
    assert (inst == a).sum() > 300 and (inst == b).sum() > 10     # a swap moves both parts' pixels
    write_png(scene / "left" / "instance.png", np.where(inst == a, b, np.where(inst == b, a, inst)).astype(np.uint16))
    done = verify(tmp_path / "shelf", "--no-physics")
    assert done.returncode == 1, done.stdout
    assert "FAIL 000000/left crossview: into right:" in done.stdout, done.stdout
    assert "FAIL 000000/right crossview: into left:" in done.stdout, done.stdout
    assert "FAIL 000000/left recast: instance differs at" in done.stdout, done.stdout
    assert " ids:" not in done.stdout and "000000/right recast" not in done.stdout, done.stdout
    assert "2 scene(s) verified, 1 failed" in done.stdout


def test_verify_recast_catches_a_depth_patch_and_a_wrong_class(datasets, tmp_path):
    """A single view (no other view to compare with): a 16 x 16 patch of depth 2 cm nearer, and one item's pixels
    given another valid class id in semantic.png, differ from the scene re-cast from scene.json."""
    scene = copy(datasets, "tote", tmp_path)
    depth = read_exr(scene / "cam0" / "depth.exr")["Z"]
    depth[40:56, 40:56] = np.where(depth[40:56, 40:56] > 0, depth[40:56, 40:56] - 0.02, 0)
    write_depth(scene / "cam0" / "depth.exr", depth)
    other = tmp_path / "tote" / "scenes" / "000001"
    spec = json.loads((other / "scene.json").read_text())
    item = next(o for o in spec["objects"] if o["role"] == "item")
    sem = read_png(other / "cam0" / "semantic.png")
    inst = read_png(other / "cam0" / "instance.png")
    assert (inst == item["instance_id"]).sum() > 20
    wrong = 2 if item["semantic_id"] != 2 else 3      # the tote's class (or the light's): a valid id, the wrong one
    write_png(other / "cam0" / "semantic.png", np.where(inst == item["instance_id"], wrong, sem).astype(np.uint16))
    done = verify(tmp_path / "tote", "--no-physics")
    assert done.returncode == 1
    assert "FAIL 000000/cam0 recast: depth differs at" in done.stdout, done.stdout
    assert "FAIL 000001/cam0 recast: semantic differs at" in done.stdout, done.stdout
    assert "2 scene(s) verified, 2 failed" in done.stdout


def test_verify_catches_a_misaligned_view(datasets, tmp_path):
    scene = copy(datasets, "mvs", tmp_path)
    spec = json.loads((scene / "scene.json").read_text())
    w2c = np.asarray(spec["cameras"][2]["world_to_camera"])
    w2c[0, 3] += 0.01                                        # the camera record says 1 cm to the side
    spec["cameras"][2]["world_to_camera"] = w2c.tolist()
    (scene / "scene.json").write_text(json.dumps(spec))
    cam = json.loads((scene / "view2" / "camera.json").read_text())
    cam["world_to_camera"] = w2c.tolist()
    (scene / "view2" / "camera.json").write_text(json.dumps(cam))
    done = verify(tmp_path / "mvs", "--no-physics")
    assert done.returncode == 1 and "FAIL 000000/view2 multiview:" in done.stdout, done.stdout


def test_verify_catches_a_missing_file_and_a_floating_item(datasets, tmp_path):
    scene = copy(datasets, "tote", tmp_path)
    (scene / "cam0" / "normal.exr").unlink()
    other = tmp_path / "tote" / "scenes" / "000001"
    spec = json.loads((other / "scene.json").read_text())
    spec["objects"][0]["pose"][2][3] += 0.05                 # 5 cm up in the air
    (other / "scene.json").write_text(json.dumps(spec))
    done = verify(tmp_path / "tote")
    assert done.returncode == 1
    assert "FAIL 000000/cam0 files: normal.exr is missing" in done.stdout, done.stdout
    # the lifted item is named (items resting on it move too)
    assert re.search(r"FAIL 000001 physics: items \[1[,\]].* not at rest: item 1 moved", done.stdout), done.stdout


def test_verify_overlap_passes_fresh_data_and_names_an_item_sunk_1_cm(datasets, tmp_path):
    scene = copy(datasets, "tote", tmp_path)
    fresh = verify(tmp_path / "tote", "--no-physics", "--no-recast", "--overlap")
    assert fresh.returncode == 0, fresh.stdout
    spec = json.loads((scene / "scene.json").read_text())
    spec["objects"][0]["pose"][2][3] -= 0.01                 # 1 cm down: into the tote floor or an item below
    (scene / "scene.json").write_text(json.dumps(spec))
    done = verify(tmp_path / "tote", "--no-physics", "--no-recast", "--overlap")
    assert done.returncode == 1
    assert re.search(r"FAIL 000000 overlap: render meshes interpenetrate beyond 2 mm: .*(\b1 into|into 1 by)",
                     done.stdout), done.stdout
    assert "000001" not in done.stdout, done.stdout


def test_stats_count_what_scene_json_lists(datasets, tmp_path):
    from datagen.checks.stats import write_stats

    stats, json_path, png_path = write_stats(datasets / "mvs", tmp_path)
    items = [o for i in (0, 1) for o in json.loads((datasets / "mvs" / "scenes" / f"{i:06d}" / "scene.json")
                                                    .read_text())["objects"] if o["role"] == "item"]
    assert stats["scenes"] == 2 and stats["views"] == 12
    assert sum(stats["items_per_category"].values()) == len(items)
    assert abs(sum(stats["pixel_share_per_material_class"].values()) - 1) < 1e-9
    assert 0 < stats["depth_range_m"][0] < stats["depth_range_m"][1] < 3
    assert sum(stats["brightness_histogram"]["counts"]) == 12 * 96 * 96
    from PIL import Image
    with Image.open(png_path) as im:
        assert im.size == (960, 830) and np.asarray(im).std() > 10


def test_stats_report_items_per_compartment(datasets, tmp_path):
    from datagen.checks.stats import write_stats

    stats, json_path, _ = write_stats(datasets / "shelf", tmp_path)
    counts, occupancy = [], []
    for i in (0, 1):
        spec = json.loads((datasets / "shelf" / "scenes" / f"{i:06d}" / "scene.json").read_text())
        items = [o["container_id"] for o in spec["objects"] if o["role"] == "item"]
        counts += [items.count(c["container_id"]) for c in spec["containers"]]
        occupancy += [c["occupancy"] for c in spec["containers"]]
    c = json.loads(json_path.read_text())["compartments"]
    assert c == stats["compartments"] and c["count"] == len(counts)
    assert c["items_per_compartment_histogram"] == np.bincount(counts).tolist()
    filled = [n for n in counts if n]
    assert abs(c["mean_items_per_nonempty"] - np.mean(filled)) < 1e-9
    assert abs(c["empty_share"] - counts.count(0) / len(counts)) < 1e-9
    assert abs(c["mean_occupancy"] - np.mean(occupancy)) < 1e-9 and 0 < c["mean_occupancy"] < 1
