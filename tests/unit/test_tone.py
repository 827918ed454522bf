"""The tone curve (scene_dir/tone.py): `clip` is DESIGN.md's sRGB(clip(e x linear)); `shoulder` is linear to its
knee, smooth there, increasing, white at `white`, and its inverse is exact; auto exposure meters through it."""
import numpy as np
import pytest

from datagen.checks.exposure import exposed
from datagen.render.exposure import WHITE, meter
from datagen.scene_dir import tone
from datagen.scene_dir.imageio import to_srgb8
from datagen.spec.models import AutoExposureSpec, ToneSpec

SHOULDER = ToneSpec(curve="shoulder", knee=0.5, white=16.0)


def test_clip_is_the_design_contract():
    x = np.linspace(-1, 3, 401)
    assert np.array_equal(tone.display(x), np.clip(x, 0, 1))
    assert tone.inverse(0.7) == 0.7 and tone.saturation() == 1.0


def test_shoulder_is_linear_below_the_knee_and_white_at_white():
    x = np.linspace(0, 0.5, 51)
    assert np.array_equal(tone.display(x, SHOULDER), x)
    assert tone.display(np.array([16.0, 40.0, np.inf]), SHOULDER) == pytest.approx([1, 1, 1])
    assert tone.saturation(SHOULDER) == 16.0


def test_shoulder_is_increasing_and_smooth_at_the_knee():
    x = np.linspace(0, 16, 200001)
    y = tone.display(x, SHOULDER)
    assert np.all(np.diff(y) > 0)
    slope = np.diff(y) / np.diff(x)
    at_knee = np.searchsorted(x, 0.5)
    assert slope[at_knee - 1] == pytest.approx(1.0, abs=1e-3)
    assert slope[at_knee + 1] == pytest.approx(1.0, abs=1e-3)      # C1: no kink in the gradation
    assert y[np.searchsorted(x, 4.0)] < 0.95                       # 3 stops over the knee still below white


@pytest.mark.parametrize("y", [0.1, 0.5, 0.6, 0.8, 0.95, WHITE, 1.0])
def test_shoulder_inverse_is_exact(y):
    assert tone.display(np.array([tone.inverse(y, SHOULDER)]), SHOULDER)[0] == pytest.approx(y, abs=1e-9)


def test_a_dark_pod_with_white_labels_meets_both_bounds_only_with_the_shoulder():
    """Dark fabric (0.02) with 2 % white labels 30x brighter: clip must choose between a dark median and
    clipped labels; the shoulder keeps the median at the key and the labels below white."""
    img = np.full((50, 50, 3), 0.02, np.float32)
    img[:1, :] = 0.6
    valid = np.ones((50, 50), bool)
    aim = AutoExposureSpec(key=0.3, clip_share=0.003)
    for curve, within in ((tone.CLIP, False), (SHOULDER, True)):
        exposure, _ = meter(aim, [img], [valid], [img], [valid], curve)
        stats = exposed(to_srgb8(img, exposure, curve), valid)
        assert stats.within is within, (curve.curve, stats)
        assert stats.clipped < 0.01


def test_the_sensor_is_exposed_to_the_right():
    """The full well holds the scene's metered highlight (at least white): a scene of little contrast keeps
    the electrons of a plain exposure, a high-contrast one spends the shoulder's headroom."""
    from datagen.render.exposure import sensor_white
    from datagen.spec.models import RenderSpec

    def render(exposure, highlight, curve=SHOULDER, metered=True):
        aim = AutoExposureSpec(key=0.3, clip_share=0.003, metered_median=0.1 if metered else None,
                               metered_highlight=highlight, metered_frame_highlight=highlight / 2)
        return RenderSpec(spp=1, max_depth=4, exposure=exposure, seed=0, auto_exposure=aim, tone=curve)

    assert sensor_white(render(3.0, 0.2)) == 1.0                        # highlight at 0.6 of white
    assert sensor_white(render(3.0, 2.0)) == pytest.approx(6.0)          # highlight 6x white: the shoulder
    assert sensor_white(render(3.0, 9.0)) == 16.0                        # never past the curve's white
    assert sensor_white(render(3.0, 2.0, tone.CLIP)) == 1.0
    assert sensor_white(render(1.0, 2.0, metered=False)) == 16.0          # fixed exposure: the whole curve
