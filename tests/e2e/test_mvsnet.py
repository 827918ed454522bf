"""ToteMVS six-view scenes and the MVSNet export, read back the way MVSFormer and IterMVS read it."""
import re

import numpy as np
import pytest
import yaml
from PIL import Image

from datagen.checks.verify import reprojection_errors
from datagen.exporters.base import ExportError, split_scans
from datagen.exporters.mvsnet import export_mvsnet
from datagen.exporters.pfm import pfm_bytes, read_pfm
from datagen.geometry.cameras import invert_rigid
from datagen.recipe.models import parse_recipe
from datagen.run.local import run_local
from datagen.scene_dir.reader import complete_scenes, load_view, scene_json

from helpers import ROOT


def mvs_recipe(**render):
    """tote_mvs.yaml at 96x96 and 4 spp, lit by the procedural studio (the shared HDRIs may be absent)."""
    data = yaml.safe_load((ROOT / "scenes" / "tote_mvs.yaml").read_text())
    data["lighting"]["environment"] = {"type": "studio", "radiance": 0.8}
    data["camera"]["resolution"] = [96, 96]
    data["render"].update(spp=4, **render)
    return parse_recipe(data, "tote_mvs.yaml (test)")


@pytest.fixture(scope="module")
def mvs_dataset(backend, catalog, tmp_path_factory):
    out = tmp_path_factory.mktemp("tote_mvs")
    outcomes = run_local(mvs_recipe(), catalog, 0, [0, 1], out, {}, progress=False)
    assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    return out


def read_cam(path):
    """Exactly the loaders' parse (blended_dataset_ms.py / blendedmvs.py): by line number."""
    lines = [line.rstrip() for line in open(path).readlines()]
    extrinsic = np.fromstring(" ".join(lines[1:5]), dtype=np.float64, sep=" ").reshape(4, 4)
    intrinsic = np.fromstring(" ".join(lines[7:10]), dtype=np.float64, sep=" ").reshape(3, 3)
    return extrinsic, intrinsic, [float(v) for v in lines[11].split()]


def read_pairs(path):
    """pair.txt the loaders' way: int(readline()), ids from split()[1::2]."""
    pairs = {}
    with open(path) as f:
        for _ in range(int(f.readline())):
            ref = int(f.readline().rstrip())
            pairs[ref] = [int(x) for x in f.readline().rstrip().split()[1::2]]
    return pairs


def test_six_views_share_k_and_look_at_the_tote(mvs_dataset):
    scene = complete_scenes(mvs_dataset)[0]
    spec = scene_json(scene)
    assert spec["views"] == [f"view{k}" for k in range(6)]
    assert len({str(c["K"]) for c in spec["cameras"]}) == 1
    centres = [invert_rigid(np.asarray(c["world_to_camera"]))[:3, 3] for c in spec["cameras"]]
    radii = [np.hypot(c[0], c[1]) for c in centres]
    assert max(radii) - min(radii) < 0.05 and min(radii) > 0.35
    angles = sorted(np.degrees(np.arctan2(c[1], c[0])) % 360 for c in centres)
    assert np.allclose(np.diff(angles), 60, atol=5)


def test_pfm_reads_back_exactly_bottom_row_first(tmp_path):
    depth = np.random.default_rng(0).uniform(0.3, 2.0, (7, 5)).astype(np.float32)
    depth[0, 0] = 0.0
    data = pfm_bytes(depth)
    assert data.startswith(b"Pf\n5 7\n-1.0\n")
    first_row_in_file = np.frombuffer(data[len(b"Pf\n5 7\n-1.0\n"):][:20], dtype="<f4")
    assert np.array_equal(first_row_in_file, depth[-1])
    (tmp_path / "d.pfm").write_bytes(data)
    assert np.array_equal(read_pfm(tmp_path / "d.pfm"), depth)


@pytest.mark.parametrize("size", [None, (128, 96), (64, 48)], ids=["as-rendered", "up-and-crop", "down-and-crop"])
def test_export_reprojects_within_a_millimetre_and_brackets_depth(mvs_dataset, tmp_path, size):
    summary = export_mvsnet(mvs_dataset, tmp_path, size=size)
    assert summary.scans == ["000000", "000001"] and not summary.skipped
    scan = tmp_path / "000000"
    scene = complete_scenes(mvs_dataset)[0]
    views = []
    for k in range(6):
        w2c, K, line = read_cam(scan / "cams" / f"{k:08d}_cam.txt")
        depth = read_pfm(scan / "rendered_depth_maps" / f"{k:08d}.pfm")
        with Image.open(scan / "blended_images" / f"{k:08d}.jpg") as im:
            assert im.mode == "RGB" and im.size == (depth.shape[1], depth.shape[0])
        if size is not None:
            assert im.size == size
        d_min, interval, n, d_max = line
        assert n == 192 and 0 < d_min and interval == pytest.approx((d_max - d_min) / 191, rel=1e-8)
        valid = depth > 0
        assert d_min <= depth[valid].min() and depth[valid].max() <= d_max
        assert np.allclose(w2c, load_view(scene, f"view{k}").world_to_camera, atol=1e-9)
        if size is None:   # as rendered, the PFM holds the scene's depth exactly
            assert np.array_equal(depth, load_view(scene, f"view{k}").depth)
        views.append((w2c, K, depth))
    diffuse = load_view(scene, "view0").material == 1
    if size is None:
        w2c_i, K_i, depth_i = views[0]
        mask = diffuse & (depth_i > 0)
        errors = [_reprojection_errors(views[0], views[j], mask) for j in (1, 2, 4, 5)]
    else:
        errors = [_reprojection_errors(views[0], views[j], views[0][2] > 0) for j in (1, 5)]
    for e in errors:
        assert len(e) > 200 and np.median(e) < 1e-3, (len(e), np.median(e))


def _reprojection_errors(view_i, view_j, mask):
    """|z_j - z| for view i's masked pixels that land on one smooth surface of view j (datagen verify's check,
    here fed only what the export files hold)."""
    (w2c_i, K_i, d_i), (w2c_j, K_j, d_j) = view_i, view_j
    as_view = lambda w2c, K, d: {"w2c": w2c, "K": K, "depth": d, "normal": None, "instance": None}
    return reprojection_errors(as_view(w2c_i, K_i, np.where(mask, d_i, 0)), as_view(w2c_j, K_j, d_j))


def test_pair_txt_ranks_neighbours_above_the_opposite_view(mvs_dataset, tmp_path):
    export_mvsnet(mvs_dataset, tmp_path)
    pairs = read_pairs(tmp_path / "000000" / "cams" / "pair.txt")
    assert sorted(pairs) == list(range(6))
    for ref, sources in pairs.items():
        assert sorted(sources) == [j for j in range(6) if j != ref]
        neighbours, opposite = {(ref + 1) % 6, (ref - 1) % 6}, (ref + 3) % 6
        assert set(sources[:2]) == neighbours and sources.index(opposite) >= 2
    text = (tmp_path / "000000" / "cams" / "pair.txt").read_text()
    assert "\n\n" not in text and re.fullmatch(r"(\d+\n)((\d+\n)(\d+( \d+ [0-9.e+-]+)+\n)){6}", text)


def test_mvsformer_nesting_lists_and_split(mvs_dataset, tmp_path):
    summary = export_mvsnet(mvs_dataset, tmp_path, split=(0.5, 0.5, 0.0), split_seed=3)
    assert (tmp_path / "000001" / "000001" / "000001" / "blended_images" / "00000005.jpg").is_file()
    train = (tmp_path / "train_list.txt").read_text().split()
    val = (tmp_path / "val_list.txt").read_text().split()
    assert sorted(train + val) == ["000000", "000001"] and not set(train) & set(val)
    assert summary.splits == split_scans(["000000", "000001"], (0.5, 0.5, 0.0), 3)
    assert split_scans([f"{i:06d}" for i in range(100)], (0.95, 0.05, 0.0), 0)["val"].__len__() == 5


def test_eval_layout_keeps_cams_1_out_of_mvsformers_folder(mvs_dataset, tmp_path):
    export_mvsnet(mvs_dataset, tmp_path, layout="eval")
    mvsformer, itermvs = tmp_path / "mvsformer" / "000000", tmp_path / "itermvs" / "000000"
    assert (mvsformer / "pair.txt").is_file() and (mvsformer / "images" / "00000000.jpg").is_file()
    assert (mvsformer / "cams" / "00000005_cam.txt").is_file() and not (mvsformer / "cams_1").exists()
    assert (itermvs / "cams_1" / "00000005_cam.txt").read_text() == (mvsformer / "cams" / "00000005_cam.txt").read_text()
    assert (itermvs / "images" / "00000003.jpg").is_file() and (itermvs / "pair.txt").is_file()
    assert (tmp_path / "mvsformer" / "test_list.txt").read_text().split() == ["000000", "000001"]


def test_single_view_scenes_are_refused_by_name(backend, catalog, tmp_path):
    from helpers import tiny_recipe

    run_local(tiny_recipe(), catalog, 0, [0], tmp_path / "single", {}, progress=False)
    with pytest.raises(ExportError, match=r"000000: .*1 view\(s\); multi-view stereo needs at least 3"):
        export_mvsnet(tmp_path / "single", tmp_path / "out")
