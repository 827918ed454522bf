"""`datagen overlay`'s numpy parts: band placement against a photo's depth, compositing and the hazy blur, the
band tint's HSL, augmentations, reading photos / depth / intrinsics and their one-line errors."""
import json

import numpy as np
import pytest
from PIL import Image

from datagen.geometry.barriers import band_part
from datagen.geometry.cameras import intrinsics
from datagen.overlay.augment import augment, draw_augment
from datagen.overlay.composite import blur_sigma, composite, variable_blur
from datagen.overlay.config import AugmentCfg, HslCfg, PlaceCfg, load_overlay
from datagen.overlay.hsl import draw_hsl, tinted
from datagen.overlay.photos import PhotoError, find_shots, linear, read_intrinsics, read_photo
from datagen.overlay.placement import camera_pose, place_band
from datagen.recipe.models import BandsCfg, RecipeError
from datagen.scene_dir.imageio import to_srgb8
from datagen.spec.models import MaterialSpec

from helpers import ROOT

W, H = 160, 120
K = intrinsics(W, H, 60.0)


def test_a_band_hangs_its_gap_in_front_of_the_nearest_surface_under_it():
    depth = np.full((H, W), 1.5, np.float32)
    depth[60:, 40:90] = 0.8                   # a box in the lower half of the view
    depth[5, 5] = 0.01                        # one bad depth pixel: a low percentile, not the minimum
    place = PlaceCfg(front_gap={"uniform": [0.03, 0.03]})
    for seed in range(20):
        placed = place_band(BandsCfg(), place, K, (H, W), depth, 1.2, np.random.default_rng(seed))
        part = band_part(placed.params)
        w2c = camera_pose(1.2)
        cam = part.vertices @ w2c[:3, :3].T + w2c[:3, 3]
        u, v = cam[:, 0] / cam[:, 2] * K[0, 0] + K[0, 2], cam[:, 1] / cam[:, 2] * K[1, 1] + K[1, 2]
        seen = (u >= 0) & (u < W) & (v >= 0) & (v < H)
        assert (~seen).any(), "the band's anchors lie outside the view"
        covered = depth[np.clip(v[seen].astype(int), 0, H - 1), np.clip(u[seen].astype(int), 0, W - 1)]
        expected = 0.8 if (covered < 1.0).any() else 1.5
        record = placed.record
        assert record["nearest"] == pytest.approx(expected, abs=1e-6)
        assert record["distance"] == pytest.approx(expected - 0.03, abs=1e-6)
        # its centre line at that distance; bow only brings it nearer, twist turns an edge back by at most this
        twist = placed.params["width"] / 2 * np.sin(np.radians(abs(placed.params["twist_deg"])))
        assert cam[:, 2].max() <= expected - 0.03 + twist + 1e-9 < expected


def test_without_depth_the_band_stands_at_a_drawn_distance():
    placed = place_band(BandsCfg(), PlaceCfg(distance={"uniform": [0.7, 0.7]}), K, (H, W), None, 1.2,
                        np.random.default_rng(0))
    assert placed.record["distance"] == pytest.approx(0.7) and placed.record["nearest"] is None


def test_composite_is_the_photo_outside_and_t_photo_plus_l_inside():
    rng = np.random.default_rng(0)
    photo = rng.uniform(0, 1, (H, W, 3)).astype(np.float32)
    mask = np.zeros((H, W), bool)
    mask[40:50] = True
    T = np.full((H, W, 3), 0.6, np.float32)
    L = np.full((H, W, 3), 0.05, np.float32)
    out = composite(photo, T, L, mask, np.zeros((H, W)), np.zeros((H, W)))
    assert np.array_equal(out[~mask], photo[~mask])
    assert np.allclose(out[mask], 0.6 * photo[mask] + 0.05)
    # the 8-bit photo survives the round trip through linear radiance exactly
    srgb = rng.integers(0, 256, (H, W, 3)).astype(np.uint8)
    assert np.array_equal(to_srgb8(linear(srgb) / 0.7, 0.7), srgb)


def test_the_hazy_blur_grows_with_the_gap_behind_the_band_and_keeps_energy():
    sigma = blur_sigma(100.0, np.full((2,), 0.05), np.array([0.5, 0.5]), np.array([0.6, 1.5]))
    assert sigma[0] < sigma[1] and sigma[1] == pytest.approx(100 * np.tan(0.05) * 1.0 / 1.5)
    image = np.zeros((64, 64, 3), np.float32)
    image[32, 32] = 1.0
    blurred = variable_blur(image, np.full((64, 64), 3.0, np.float32))
    assert blurred.sum() == pytest.approx(3.0, rel=1e-3) and blurred[32, 32, 0] < 0.05


def test_hsl_recolours_the_tint_and_is_recorded():
    material = MaterialSpec(family="soft_plastic", material_class=4, bsdf={"type": "thindielectric"})
    draw = draw_hsl(HslCfg(hue_deg=240.0, saturation=0.5, lightness=0.8), np.random.default_rng(0))
    tint = tinted(material, draw).bsdf["specular_transmittance"]
    assert draw == {"hue_deg": 240.0, "saturation": 0.5, "lightness": 0.8}
    assert tint[2] > tint[0] == pytest.approx(tint[1]) and max(tint) <= 1.0   # blue, lightness 0.8


def test_augmentations_are_off_by_default_and_drawn_when_on():
    image = np.full((8, 8, 3), 0.5, np.float32)
    assert draw_augment(AugmentCfg(), np.random.default_rng(0)) == {}
    assert augment(image, {}) is image
    draw = draw_augment(AugmentCfg(enabled=True), np.random.default_rng(0))
    assert 0.6 <= draw["brightness"] <= 1.2 and all(0.9 <= g <= 1.1 for g in draw["gain"])
    assert draw["box_blur_px"] in (1, 2, 3, 4)
    assert np.allclose(augment(image, draw)[0, 0], 0.5 * draw["brightness"] * np.array(draw["gain"]))


def test_photos_depth_and_intrinsics_read_and_fail_in_one_line(tmp_path):
    Image.fromarray(np.zeros((H, W, 3), np.uint8)).save(tmp_path / "a_left.png")
    Image.fromarray(np.zeros((H, W, 3), np.uint8)).save(tmp_path / "a_right.png")
    Image.fromarray(np.zeros((H, W, 3), np.uint8)).save(tmp_path / "b.jpg")
    (tmp_path / "notes.txt").write_text("not a photo")
    shots = find_shots(tmp_path)
    assert [(s.name, [p.name for p in s.paths]) for s in shots] == [("a", ["a_left.png", "a_right.png"]),
                                                                    ("b", ["b.jpg"])]
    depth_dir = tmp_path / "depth"
    depth_dir.mkdir()
    Image.fromarray(np.full((H, W), 1234, np.uint16)).save(depth_dir / "b.png")
    assert read_photo(tmp_path / "b.jpg", depth_dir).depth[0, 0] == pytest.approx(1.234)
    np.save(depth_dir / "a_left.npy", np.ones((H, W + 1), np.float32))
    with pytest.raises(PhotoError, match=r"a_left.npy: depth is 161x120, its photo a_left.png is 160x120"):
        read_photo(tmp_path / "a_left.png", depth_dir)
    with pytest.raises(PhotoError, match="missing intrinsics"):
        read_intrinsics(None, None, None)
    (tmp_path / "K.json").write_text(json.dumps({"fx": 100, "fy": 100, "cx": 80}))
    with pytest.raises(PhotoError, match=r"K.json: cy: missing"):
        read_intrinsics(tmp_path / "K.json", None, None)
    (tmp_path / "K.json").write_text(json.dumps({"K": K.tolist(), "width": W, "height": H, "baseline": 0.06}))
    intr = read_intrinsics(tmp_path / "K.json", None, None)
    assert intr.baseline == 0.06 and np.array_equal(intr.for_size(W, H, tmp_path), K)
    with pytest.raises(PhotoError, match="is 80x60, the intrinsics are for 160x120"):
        intr.for_size(80, 60, tmp_path / "small.png")


def test_overlay_recipe_errors_name_the_file_and_key(tmp_path):
    cfg, base = load_overlay(ROOT / "scenes" / "overlay.yaml")
    assert base.layout == "shelf" and not cfg.augment.enabled
    bad = tmp_path / "overlay.yaml"
    bad.write_text(f"recipe: {ROOT / 'scenes' / 'shelf.yaml'}\nbands: {{front_gapp: 0.1}}\n")
    with pytest.raises(RecipeError, match=r"overlay.yaml: bands.front_gapp") as e:
        load_overlay(bad)
    assert "\n" not in str(e.value)
    bad.write_text(f"recipe: {ROOT / 'scenes' / 'tote.yaml'}\n")
    with pytest.raises(RecipeError, match="expected a shelf recipe"):
        load_overlay(bad)
