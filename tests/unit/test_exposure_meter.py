"""Auto exposure (render/exposure.py) on arrays: it aims the median of the valid pixels at the key, lowers the
exposure to keep highlights below white, meters the valid pixels only; ceiling grids (layouts/lighting.py)."""
import numpy as np
import pytest

from datagen.checks.exposure import exposed
from datagen.layouts.lighting import ceiling_fixtures
from datagen.recipe.models import CeilingCfg
from datagen.render.exposure import WHITE, luminance, meter
from datagen.scene_dir.imageio import to_srgb8
from datagen.spec.models import AutoExposureSpec

AIM = AutoExposureSpec(key=0.3, clip_share=0.003)


def grey(value, shape=(40, 50)):
    return np.full((*shape, 3), value, np.float32)


def test_exposure_puts_the_median_of_the_valid_pixels_at_the_key():
    rng = np.random.default_rng(0)
    img = rng.uniform(0.02, 0.1, (40, 50, 3)).astype(np.float32)
    valid = np.ones((40, 50), bool)
    exposure, record = meter(AIM, [img], [valid], [img], [valid])
    assert np.median(luminance(img * exposure)) == pytest.approx(0.3, rel=1e-4)
    assert record.metered_median == pytest.approx(float(np.median(luminance(img))))
    stats = exposed(to_srgb8(img, exposure), valid)           # what the PNG shows: the bounds
    assert stats.within and stats.clipped == 0.0


def test_background_pixels_do_not_move_the_median():
    img, valid = grey(0.05), np.ones((40, 50), bool)
    img[:, :10], valid[:, :10] = 0.0, False                  # no hit: black environment
    exposure, _ = meter(AIM, [img], [valid], [img], [valid])
    assert exposure == pytest.approx(0.3 / 0.05, rel=1e-5)


def test_highlights_lower_the_exposure_until_at_most_the_clip_share_clips():
    img, valid = grey(0.05), np.ones((40, 50), bool)
    img[:2, :] = 2.0                                          # 4 % of the scene is a bright shelf edge
    exposure, record = meter(AIM, [img], [valid], [img], [valid])
    assert exposure == pytest.approx(WHITE / 2.0)
    assert record.key_exposure == pytest.approx(6.0) and exposure < record.key_exposure
    assert exposed(to_srgb8(img, exposure), valid).clipped == 0.0


def test_one_exposure_covers_every_written_image():
    """The paired image without the barrier is brighter behind it: its highlights count as well."""
    with_band, without = grey(0.05), grey(0.05)
    without[:3, :] = 3.0
    valid = np.ones((40, 50), bool)
    exposure, _ = meter(AIM, [with_band], [valid], [with_band, without], [valid, valid])
    assert exposure == pytest.approx(WHITE / 3.0)


def test_small_lamps_in_the_background_may_clip_but_not_a_large_share_of_the_frame():
    img, valid = grey(0.05), np.ones((40, 50), bool)
    img[0, :4], valid[0, :4] = 50.0, False                    # a lamp of the environment: 0.2 % of the frame
    assert meter(AIM, [img], [valid], [img], [valid])[0] == pytest.approx(6.0, rel=1e-5)
    img[:2, :], valid[:2, :] = 50.0, False                    # a window over 4 % of the frame
    assert meter(AIM, [img], [valid], [img], [valid])[0] == pytest.approx(WHITE / 50.0)


def test_a_black_image_keeps_exposure_one():
    img = grey(0.0)
    assert meter(AIM, [img], [np.ones((40, 50), bool)], [img], [np.ones((40, 50), bool)])[0] == 1.0


def test_ceiling_rows_are_a_regular_grid_of_alternately_tilted_fixtures():
    cfg = CeilingCfg(rows=3, per_row=4, row_spacing=3.0, spacing=2.5, height=6.0, size=(1.2, 0.3),
                     center_xy=(0.5, -1.0), tilt_deg=30.0, spectrum="led_neutral_white", radiance=200.0)
    fixtures = ceiling_fixtures(cfg, np.random.default_rng(0))
    centres = np.array([f.center for f in fixtures])
    assert len(fixtures) == 12 and np.all(centres[:, 2] == 6.0)
    assert sorted(set(np.round(centres[:, 1], 6))) == [-4.0, -1.0, 2.0]
    assert np.allclose(np.diff(sorted(set(np.round(centres[:, 0], 6)))), 2.5)
    assert centres[:, 0].mean() == pytest.approx(0.5) and centres[:, 1].mean() == pytest.approx(-1.0)
    assert [f.tilt_deg for f in fixtures[:4]] == [30.0, -30.0, 30.0, -30.0]
    assert len({f.emission for f in fixtures}) == 1           # one fixture type per scene
