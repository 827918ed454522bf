"""`datagen overlay` on real photographic content: pinhole views cut from the real HDR panoramas of the test
material (skipped without it); the stereo pair's bands consistent in 3D; bad input one line each, the rest going on."""
import hashlib
import json

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from datagen.cli.main import main
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.shards.writer import shard_dataset

from hdri_views import pinhole_view, save
from helpers import ASSETS_REAL, ROOT

HDRI = ASSETS_REAL / "hdri"
needs_hdri = pytest.mark.skipif(not HDRI.is_dir(), reason=f"real HDR panoramas not found at {HDRI}")
W, H, FOV, BASELINE = 96, 72, 60.0, 0.08


def overlay_recipe(tmp_path, **bands):
    """scenes/overlay.yaml at 4 spp, with `bands` changed."""
    data = yaml.safe_load((ROOT / "scenes" / "overlay.yaml").read_text())
    data["recipe"] = str(ROOT / "scenes" / "shelf.yaml")
    data["render"]["spp"] = 4
    data["bands"].update(bands)
    path = tmp_path / "overlay.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def run(*args):
    result = CliRunner().invoke(main, ["overlay", *map(str, args)])
    return result.exit_code, result.output


@needs_hdri
def test_real_photos_get_bands_and_stay_exact_outside_them(backend, tmp_path):
    photos = tmp_path / "photos"
    photos.mkdir()
    save(pinhole_view(HDRI / "empty_warehouse_01_1k.hdr", W, H, FOV, yaw_deg=30), photos / "warehouse.png")
    save(pinhole_view(HDRI / "st_fagans_interior_1k.hdr", W, H, FOV, yaw_deg=100), photos / "interior.jpg")
    out = tmp_path / "out"
    code, output = run(photos, out, "--fov", FOV, "--recipe", overlay_recipe(tmp_path, count=2), "--per-photo", 2)
    assert code == 0, output
    scenes = sorted((out / "scenes").iterdir())
    assert [s.name for s in scenes] == ["000000", "000001", "000002", "000003"]
    drawn = set()
    for scene in scenes:
        spec = json.loads((scene / "scene.json").read_text())
        photo_file = photos / spec["overlay"]["photos"][0]
        assert spec["overlay"]["photo_sha256"][0] == hashlib.sha256(photo_file.read_bytes()).hexdigest()
        assert len(spec["barriers"]) == 2 and spec["overlay"]["augment"] == {}
        drawn.add(json.dumps(spec["barriers"][0]["params"]))
        view = scene / "cam0"
        rgb, photo = read_png(view / "rgb.png"), read_png(view / "rgb_nobarrier.png")
        mask = read_png(view / "barrier_mask.png").astype(bool)
        T = np.stack([read_exr(view / "transmittance.exr")[c] for c in "RGB"], -1)
        first = read_exr(view / "depth_first.exr")["Z"]
        from PIL import Image
        with Image.open(photo_file) as im:
            assert np.array_equal(photo, np.asarray(im.convert("RGB")))       # the photo as it was
        assert mask.mean() > 0.03
        assert np.array_equal(rgb[~mask], photo[~mask])                       # exact outside the bands
        assert np.abs(rgb[mask].astype(int) - photo[mask]).mean() > 3         # the bands change what they cover
        # spectral -> RGB: a bluish tint's blue may pass 1 (sRGB's blue subtracts Y, which the tint lowers); its
        # luminance cannot
        luminance = T[mask] @ np.array([0.2126, 0.7152, 0.0722])
        assert (T[~mask] == 1).all() and (T[mask] > 0).all() and (luminance <= 1.0).all() and luminance.mean() < 0.95
        assert (first[mask] > 0.1).all() and (first[~mask] == 0).all()        # no depth given: 0 off the bands
    assert len(drawn) == 4                                                    # every scene its own bands
    summary = shard_dataset([out], tmp_path / "shards", unit="view", per_shard=None, max_bytes=10**9,
                            fractions=(1.0, 0.0, 0.0), seed=0, with_exr=False, progress=lambda xs: xs)
    assert sum(summary.counts.values()) == 4


@needs_hdri
def test_stereo_pair_bands_are_consistent_in_3d(backend, tmp_path):
    photos = tmp_path / "photos"
    photos.mkdir()
    for name, shift in (("shelf_left", 0.0), ("shelf_right", BASELINE)):
        save(pinhole_view(HDRI / "empty_warehouse_01_1k.hdr", W, H, FOV, yaw_deg=200, shift_m=shift),
             photos / f"{name}.png")
    out = tmp_path / "out"
    recipe = overlay_recipe(tmp_path, count=1, angle_deg={"uniform": [20, 30]}, distance={"uniform": [0.35, 0.45]})
    code, output = run(photos, out, "--fov", FOV, "--baseline", BASELINE, "--recipe", recipe)
    assert code == 0, output
    scene = out / "scenes" / "000000"
    assert json.loads((scene / "scene.json").read_text())["views"] == ["left", "right"]
    cams = {v: json.loads((scene / v / "camera.json").read_text()) for v in ("left", "right")}
    assert cams["right"]["baseline"] == BASELINE and cams["left"]["stereo_pair"] == ["left", "right"]
    fx = cams["left"]["K"][0][0]
    masks = {v: read_png(scene / v / "barrier_mask.png").astype(bool) for v in cams}
    firsts = {v: read_exr(scene / v / "depth_first.exr")["Z"] for v in cams}
    # each left band pixel, moved by its disparity fx * b / z, lands on the band in the right view at the same depth
    v, u = np.nonzero(masks["left"])
    z = firsts["left"][v, u]
    d = fx * BASELINE / z
    ur = np.round(u - d).astype(int)
    inside = ur >= 0
    hit = masks["right"][v[inside], ur[inside]]
    assert hit.mean() > 0.95, f"only {hit.mean():.1%} of left band pixels land on the right view's bands"
    assert np.abs(firsts["right"][v[inside], ur[inside]][hit] - z[inside][hit]).max() < 0.01
    # the tilted bands' edges: the integer shift that best overlays the masks is the disparity of the bands' depth
    shifts = np.arange(0, 40)
    overlap = [(masks["right"][:, : W - s] & masks["left"][:, s:]).sum() for s in shifts]
    assert abs(shifts[int(np.argmax(overlap))] - np.median(d)) <= 1.0


@needs_hdri
def test_bad_photos_are_one_line_each_and_the_rest_goes_on(backend, tmp_path):
    photos, depth = tmp_path / "photos", tmp_path / "depth"
    photos.mkdir()
    depth.mkdir()
    view = pinhole_view(HDRI / "studio_small_03_1k.hdr", W, H, FOV)
    (photos / "a_broken.png").write_bytes(b"\x89PNG\r\n\x1a\n not really a png")
    save(view, photos / "b_good.png")
    save(view, photos / "c_sized.png")
    np.save(depth / "c_sized.npy", np.ones((H // 2, W // 2), np.float32))
    out = tmp_path / "out"
    code, output = run(photos, out, "--fov", FOV, "--depth", depth, "--recipe", overlay_recipe(tmp_path, count=1))
    assert code == 1
    errors = [line for line in output.splitlines() if line.startswith("error:")]
    assert len(errors) == 2
    assert "a_broken.png" in errors[0] and "not a readable PNG/JPEG" in errors[0]
    assert "c_sized.npy" in errors[1] and f"{W // 2}x{H // 2}" in errors[1]
    assert sorted(p.name for p in (out / "scenes").iterdir()) == ["000001"]     # only the good one, no temp dirs
    assert (out / "scenes" / "000001" / "scene.json").is_file()
    code, output = run(photos, tmp_path / "none", "--recipe", overlay_recipe(tmp_path))
    assert code == 1 and "missing intrinsics" in output and len(output.strip().splitlines()) == 1
    assert not (tmp_path / "none").exists()
