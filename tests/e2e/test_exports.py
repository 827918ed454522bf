"""The sceneflow, crestereo, bop, mono and completion exporters on tiny datasets of every scene kind (stereo shelf
and tabletop, six-view ToteMVS, single-view tote), read back the way the training code reads them."""
import json
import logging
import shutil

import cv2
import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from datagen.cli.main import main
from datagen.exporters.base import ExportError
from datagen.exporters.bop import export_bop, silhouette
from datagen.exporters.completion import export_completion
from datagen.exporters.crestereo import disparity_png, export_crestereo
from datagen.exporters.mono import export_mono
from datagen.exporters.pfm import read_pfm
from datagen.exporters.sceneflow import export_sceneflow
from datagen.recipe.models import parse_recipe
from datagen.run.local import run_local
from datagen.scene_dir.imageio import read_exr, read_png

from helpers import ROOT, tiny_recipe


def small_recipe(name, resolution, **section):
    """A scenes/ recipe at a small resolution and 4 spp, lit by the procedural studio (no HDRI files needed)."""
    data = yaml.safe_load((ROOT / "scenes" / f"{name}.yaml").read_text())
    data["camera"]["resolution"] = list(resolution)
    data["render"]["spp"] = 4
    if data["lighting"]["environment"]["type"] == "hdri":
        data["lighting"]["environment"] = {"type": "studio", "radiance": 0.8}
    for key, changes in section.items():
        data[key].update(changes)
    return parse_recipe(data, f"{name} (test)")


@pytest.fixture(scope="module")
def mixed(backend, catalog, tmp_path_factory):
    """OUT/scenes/: 0 shelf (stereo + crops), 1-2 tabletop (stereo), 3 ToteMVS (6 views), 4 tote (cam0)."""
    base = tmp_path_factory.mktemp("exports-data")
    shelf = {"bins": {"bays": 2, "rows": 1}, "bands": {"count": 2}, "empty_probability": 0.0}
    recipes = {"shelf": (small_recipe("shelf", (160, 128), shelf=shelf), 1),
               "tabletop": (small_recipe("tabletop", (96, 96)), 2),
               "tote_mvs": (small_recipe("tote_mvs", (96, 96)), 1),
               "tote": (tiny_recipe(), 1)}
    root = base / "mixed"
    (root / "scenes").mkdir(parents=True)
    k = 0
    for name, (recipe, n) in recipes.items():
        outcomes = run_local(recipe, catalog, 0, list(range(n)), base / name, {}, progress=False)
        assert all(o.ok for o in outcomes), [o.error for o in outcomes]
        for i in range(n):
            shutil.copytree(base / name / "scenes" / f"{i:06d}", root / "scenes" / f"{k:06d}")
            k += 1
    return root


def scene_dir(root, index):
    return root / "scenes" / f"{index:06d}"


def exr(path, channel):
    return read_exr(path)[channel]


# ---------------------------------------------------------------- sceneflow

def test_sceneflow_round_trip_and_path_rule(mixed, tmp_path):
    out = tmp_path / "sf"
    summary = export_sceneflow(mixed, out, cleanpass=True)
    assert sorted(summary.exported) == ["000000", "000001", "000002"]
    assert {s.split(":")[0] for s in summary.skipped} == {"000003", "000004"}
    assert summary.splits["TRAIN"] and summary.splits["TEST"]
    sequences = json.loads((out / "sequences.json").read_text())
    found = 0
    for dstype in ("frames_finalpass", "frames_cleanpass"):
        for split in ("TRAIN", "TEST"):
            for left in sorted((out / "FlyingThings3D" / dstype / split).glob("*/*/left/*.png")):   # RAFT's glob
                path = str(left)
                right, disp = path.replace("left", "right"), path.replace(dstype, "disparity").replace(".png", ".pfm")
                disp_right = disp.replace("left", "right")
                seq = "/".join(left.parts[-5:-2])
                scene = scene_dir(mixed, int(sequences[seq]["scene"]))
                with open(disp, "rb") as f:
                    assert f.readline() == b"Pf\n"
                for pfm, view in ((disp, "left"), (disp_right, "right")):
                    d = read_pfm(pfm)
                    assert np.isfinite(d).all() and np.array_equal(d, exr(scene / view / "disparity.exr", "D"))
                source = "rgb.png" if dstype == "frames_finalpass" else "rgb_nobarrier.png"
                assert np.array_equal(read_png(left), read_png(scene / "left" / source)[..., :3])
                assert np.array_equal(read_png(right), read_png(scene / "right" / source)[..., :3])
                found += 1
    assert found == 2 * 3
    readme = (out / "README.md").read_text()
    assert "ground-truth surface behind ignored barriers" in readme and "frames_cleanpass" in readme


def test_sceneflow_crops_are_sequences(mixed, tmp_path):
    summary = export_sceneflow(mixed, tmp_path / "crops", crops=True, split=(1.0, 0.0, 0.0))
    crops = sorted(p.name for p in (scene_dir(mixed, 0) / "crops").iterdir())
    assert summary.exported == [f"000000_{c}" for c in crops]
    sequences = json.loads((tmp_path / "crops" / "sequences.json").read_text())
    for seq, where in sequences.items():
        pfm = tmp_path / "crops" / "FlyingThings3D" / "disparity" / seq / "left" / "0000.pfm"
        crop = scene_dir(mixed, 0) / "crops" / where["crop"] / "left"
        assert np.array_equal(read_pfm(pfm), exr(crop / "disparity.exr", "D"))


@pytest.mark.parametrize("name", ["my_left_data", "frames_finalpass", "frames_cleanpass", "disparity", "x.png"])
def test_sceneflow_refuses_out_paths_the_loaders_rewrite(mixed, tmp_path, name):
    with pytest.raises(ExportError, match="SceneFlow loaders rewrite"):
        export_sceneflow(mixed, tmp_path / name / "out")
    assert not (tmp_path / name).exists()


# ---------------------------------------------------------------- crestereo

def test_crestereo_disparity_within_a_64th_pixel_and_right_disparity_present(mixed, tmp_path):
    out = tmp_path / "cre"
    summary = export_crestereo(mixed, out)
    assert len(summary.exported) == 3 and summary.counts["disparity_pixels_dropped"] == 0
    lefts = sorted(out.glob("**/*_left.jpg"))                 # CREStereoDataset's glob and prefix rule
    assert len(lefts) == 3
    for left in lefts:
        prefix = str(left)[:str(left).rfind("_")]
        scene = scene_dir(mixed, int(left.name[:6]))
        for side in ("left", "right"):
            image = cv2.imread(prefix + f"_{side}.jpg", cv2.IMREAD_COLOR)
            disp = cv2.imread(prefix + f"_{side}.disp.png", cv2.IMREAD_UNCHANGED)
            assert image is not None and image.shape[2] == 3 and disp is not None and disp.dtype == np.uint16
            truth = exr(scene / side / "disparity.exr", "D")
            assert np.abs(disp.astype(np.float32) / 32 - truth).max() <= 1 / 64
            assert ((disp == 0) == (truth == 0)).all()


def test_crestereo_crops_and_nobarrier_images(mixed, tmp_path):
    summary = export_crestereo(mixed, tmp_path / "cre", crops=True, nobarrier=True, split=(1.0, 0.0, 0.0))
    assert summary.exported and all("_c" in name for name in summary.exported)
    name = summary.exported[0]
    crop = scene_dir(mixed, 0) / "crops" / name.split("_")[1] / "left"
    jpg = cv2.imread(str(tmp_path / "cre" / "train" / f"{name}_left.jpg"))[..., ::-1]
    nobarrier, rgb = read_png(crop / "rgb_nobarrier.png")[..., :3], read_png(crop / "rgb.png")[..., :3]
    assert np.abs(jpg.astype(int) - nobarrier).mean() < np.abs(jpg.astype(int) - rgb).mean()


def test_crestereo_drops_disparities_16_bits_cannot_hold():
    png, dropped = disparity_png(np.array([[0.0, 1.5, 2047.9, 2048.0, 3000.0, np.inf]], np.float32))
    assert png.tolist() == [[0, 48, 65533, 0, 0, 0]] and dropped == 3


# ---------------------------------------------------------------- bop

@pytest.fixture(scope="module")
def bop_export(mixed, catalog, tmp_path_factory):
    out = tmp_path_factory.mktemp("bop") / "bop"
    return out, export_bop(mixed, out, catalog=catalog)


def read_ply(path):
    """Our binary PLY back (x y z [nx ny nz] floats, then uchar-counted int triangles)."""
    data = path.read_bytes()
    head, body = data.split(b"end_header\n", 1)
    lines = head.decode().splitlines()
    n_v = int(next(l for l in lines if l.startswith("element vertex")).split()[-1])
    n_f = int(next(l for l in lines if l.startswith("element face")).split()[-1])
    n_p = sum(l.startswith("property float") for l in lines)
    vertices = np.frombuffer(body[:n_v * n_p * 4], "<f4").reshape(n_v, n_p)[:, :3]
    faces = np.frombuffer(body[n_v * n_p * 4:], dtype=[("n", "u1"), ("i", "<i4", (3,))])
    assert len(faces) == n_f and (faces["n"] == 3).all()
    return vertices.astype(np.float64), faces["i"]


def bop_scenes(mixed, out, summary):
    """(scene dir, scene.json, its items, BOP folder, scene_camera, scene_gt, scene_gt_info) per exported scene."""
    for name in summary.exported:
        scene = scene_dir(mixed, int(name))
        spec = json.loads((scene / "scene.json").read_text())
        folder = out / "train_pbr" / name
        yield (scene, spec, [o for o in spec["objects"] if o["role"] == "item"], folder,
               *(json.loads((folder / f).read_text()) for f in ("scene_camera.json", "scene_gt.json", "scene_gt_info.json")))


def test_bop_depth_masks_and_ids(mixed, bop_export):
    out, summary = bop_export
    assert len(summary.exported) == 5 and not summary.skipped       # every kind has items
    obj_ids = json.loads((out / "obj_ids.json").read_text())
    assert sorted(obj_ids.values()) == list(range(1, len(obj_ids) + 1))
    for scene, spec, items, folder, cams, gts, infos in bop_scenes(mixed, out, summary):
        assert sorted(cams, key=int) == [str(i) for i in range(len(spec["views"]))]
        for im, view in enumerate(spec["views"]):
            depth_mm = read_png(folder / "depth" / f"{im:06d}.png").astype(np.float64) * cams[str(im)]["depth_scale"]
            assert cams[str(im)]["depth_scale"] == 0.1
            assert np.abs(depth_mm - exr(scene / view / "depth.exr", "Z") * 1000).max() <= 0.1
            instance = read_png(scene / view / "instance.png")
            assert len(gts[str(im)]) == len(infos[str(im)]) == len(items)
            for k, (obj, info) in enumerate(zip(items, infos[str(im)])):
                visib = read_png(folder / "mask_visib" / f"{im:06d}_{k:06d}.png") > 0
                full = read_png(folder / "mask" / f"{im:06d}_{k:06d}.png") > 0
                assert visib.sum() == (instance == obj["instance_id"]).sum() == info["px_count_visib"]
                assert not (visib & ~full).any() and full.sum() == info["px_count_all"]
                assert 0 <= info["visib_fract"] <= 1
                assert gts[str(im)][k]["obj_id"] in obj_ids.values()


def test_bop_poses_reproject_models_consistently_with_k(mixed, bop_export):
    out, summary = bop_export
    info = json.loads((out / "models" / "models_info.json").read_text())
    covered = []
    for scene, spec, items, folder, cams, gts, _ in bop_scenes(mixed, out, summary):
        for im, view in enumerate(spec["views"]):
            camera = json.loads((scene / view / "camera.json").read_text())
            K, w2c = np.asarray(cams[str(im)]["cam_K"]).reshape(3, 3), np.asarray(camera["world_to_camera"])
            assert np.allclose(K, camera["K"])
            assert np.allclose(np.asarray(cams[str(im)]["cam_t_w2c"]) / 1000, w2c[:3, 3])
            instance = read_png(scene / view / "instance.png")
            for k, (obj, gt) in enumerate(zip(items, gts[str(im)])):
                R, t = np.asarray(gt["cam_R_m2c"]).reshape(3, 3), np.asarray(gt["cam_t_m2c"])
                vertices, faces = read_ply(out / "models" / f"obj_{gt['obj_id']:06d}.ply")
                pose = np.asarray(obj["pose"])
                for v_mm in (np.zeros(3), vertices[len(vertices) // 2]):   # the origin and one model vertex
                    bop = K @ (R @ v_mm + t)
                    ours = K @ (w2c @ pose @ np.append(v_mm / 1000, 1.0))[:3] * 1000
                    assert np.allclose(bop[:2] / bop[2], ours[:2] / ours[2], atol=1e-3)
                lo = [info[str(gt["obj_id"])][f"min_{a}"] for a in "xyz"]
                assert np.allclose(vertices.min(axis=0), lo, atol=1e-2)
                visible = instance == obj["instance_id"]
                if visible.sum() >= 20:   # the model posed by the BOP pose covers what the renderer saw
                    m2c = np.eye(4)
                    m2c[:3, :3], m2c[:3, 3] = R, t / 1000
                    window, (x0, y0) = silhouette(vertices / 1000, faces, K, m2c, (camera["width"], camera["height"]))
                    ys, xs = np.nonzero(visible)
                    inside = (ys - y0 < window.shape[0]) & (xs - x0 < window.shape[1]) & (ys >= y0) & (xs >= x0)
                    hit = np.zeros(len(ys), bool)
                    hit[inside] = window[ys[inside] - y0, xs[inside] - x0]
                    covered.append(hit.mean())
    assert len(covered) > 20 and np.median(covered) == 1.0 and min(covered) > 0.9, sorted(covered)[:5]


def test_bop_keeps_earlier_object_ids(mixed, bop_export, catalog, tmp_path):
    out, _ = bop_export
    earlier = json.loads((out / "obj_ids.json").read_text())
    swapped = {key: len(earlier) + 1 - i for key, i in earlier.items()}
    (tmp_path / "ids.json").write_text(json.dumps(swapped))
    export_bop(mixed, tmp_path / "again", catalog=catalog, obj_ids=tmp_path / "ids.json")
    assert json.loads((tmp_path / "again" / "obj_ids.json").read_text()) == swapped


# ---------------------------------------------------------------- mono and completion

def test_mono_arrays_equal_the_scene_files(mixed, tmp_path):
    summary = export_mono(mixed, tmp_path / "mono", split=(1.0, 0.0, 0.0))
    assert len(summary.exported) == 2 * 3 + 6 + 1 and not summary.skipped
    for name in summary.exported:
        scene, view = name.split("_", 1)
        src, folder = scene_dir(mixed, int(scene)) / view, tmp_path / "mono" / "train" / name
        depth = np.load(folder / "depth.npy")
        assert depth.dtype == np.float32 and np.array_equal(depth, exr(src / "depth.exr", "Z"))
        assert np.array_equal(read_png(folder / "valid.png"), (depth > 0).astype(np.uint8))
        assert np.array_equal(read_png(folder / "rgb.png"), read_png(src / "rgb.png")[..., :3])
        has_barriers = (src / "rgb_nobarrier.png").is_file()
        assert (folder / "rgb_nobarrier.png").is_file() == (folder / "depth_first.npy").is_file() == has_barriers
        if has_barriers:
            assert np.array_equal(np.load(folder / "depth_first.npy"), exr(src / "depth_first.exr", "Z"))
    export_mono(mixed, tmp_path / "nobarrier", nobarrier=True, split=(1.0, 0.0, 0.0))
    exported = read_png(tmp_path / "nobarrier" / "train" / "000000_left" / "rgb.png")
    assert np.array_equal(exported, read_png(scene_dir(mixed, 0) / "left" / "rgb_nobarrier.png")[..., :3])


@pytest.mark.parametrize("pattern", ["uniform", "lines"])
def test_completion_seeds_follow_density_lie_on_valid_pixels_and_repeat(mixed, tmp_path, pattern):
    density = 0.02
    summary = export_completion(mixed, tmp_path / "a", density=density, pattern=pattern, seed=3, split=(1.0, 0.0, 0.0))
    export_completion(mixed, tmp_path / "b", density=density, pattern=pattern, seed=3, split=(1.0, 0.0, 0.0))
    export_completion(mixed, tmp_path / "c", density=density, pattern=pattern, seed=4, split=(1.0, 0.0, 0.0))
    differs = 0
    for name in summary.exported:
        scene, view = name.split("_", 1)
        folder = tmp_path / "a" / "train" / name
        depth = np.load(folder / "depth_gt.npy")
        assert np.array_equal(depth, exr(scene_dir(mixed, int(scene)) / view / "depth.exr", "Z"))
        seeds = np.load(folder / "seeds.npy")
        rows, cols = seeds[:, 0].astype(int), seeds[:, 1].astype(int)
        assert seeds.shape[1] == 3 and (depth[rows, cols] > 0).all() and np.array_equal(seeds[:, 2], depth[rows, cols])
        assert len(set(zip(rows, cols))) == len(seeds)
        assert abs(len(seeds) / (depth > 0).sum() - density) <= 0.1 * density
        sparse = np.load(folder / "sparse_depth.npy")
        assert np.count_nonzero(sparse) == len(seeds) and np.array_equal(sparse[rows, cols], seeds[:, 2])
        png = read_png(folder / "sparse_depth.png")
        assert png.dtype == np.uint16
        assert np.array_equal(png, np.rint(sparse.astype(np.float64) * 1000).astype(np.uint16))
        for file in ("seeds.npy", "sparse_depth.png", "sparse_depth.npy"):
            assert (folder / file).read_bytes() == (tmp_path / "b" / "train" / name / file).read_bytes()
        differs += not np.array_equal(seeds, np.load(tmp_path / "c" / "train" / name / "seeds.npy"))
        if pattern == "lines":
            assert len(np.unique(rows)) < len(np.unique(np.nonzero(depth > 0)[0]))   # only some rows are scanned
    assert differs > len(summary.exported) // 2   # another seed draws other seeds


# ---------------------------------------------------------------- faults, OUT handling and the CLI

def test_a_scene_missing_a_file_is_skipped_with_a_warning(mixed, catalog, tmp_path, caplog):
    root = tmp_path / "data"
    for k in (1, 3):   # a tabletop and the ToteMVS scene
        shutil.copytree(scene_dir(mixed, k), root / "scenes" / f"{k:06d}")
    (root / "scenes" / "000001" / "left" / "depth.exr").unlink()
    (root / "scenes" / "000001" / "right" / "disparity.exr").unlink()
    caplog.set_level(logging.WARNING, logger="datagen.export")
    for export, kwargs in ((export_mono, {}), (export_completion, {}), (export_bop, {"catalog": catalog})):
        caplog.clear()
        summary = export(root, tmp_path / export.__name__, **kwargs)
        assert summary.skipped == ["000001: missing left/depth.exr"]
        assert summary.exported and all(name.startswith("000003") for name in summary.exported)
        assert "skipped 000001: missing left/depth.exr" in caplog.text
    for export in (export_sceneflow, export_crestereo):    # the tabletop was the only stereo scene left
        with pytest.raises(ExportError, match="missing right/disparity.exr"):
            export(root, tmp_path / export.__name__)


def test_out_is_replaced_only_when_it_is_an_earlier_export(mixed, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(ExportError, match="not an earlier datagen export"):
        export_mono(mixed, out)
    assert (out / "notes.txt").read_text() == "mine"
    export_mono(mixed, tmp_path / "again")
    export_mono(mixed, tmp_path / "again", split=(1.0, 0.0, 0.0))
    assert not (tmp_path / "again" / "val").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-")]


def test_cli_export_commands(mixed, tmp_path):
    runner = CliRunner()
    for args in (["mono"], ["completion", "--pattern", "lines", "--density", "0.05"], ["crestereo", "--crops"],
                 ["sceneflow", "--cleanpass", "--split", "0.5,0.5"]):
        result = runner.invoke(main, ["export", *args, str(mixed), str(tmp_path / args[0])])
        assert result.exit_code == 0, result.output
        assert "sample(s) in" in result.output
    result = runner.invoke(main, ["export", "sceneflow", str(mixed), str(tmp_path / "leftish")])
    assert result.exit_code != 0 and "SceneFlow loaders rewrite" in result.output
