"""The camera noise model adds the variance it states (Poisson-Gaussian, fitted on flat patches), is seeded, leaves
pairs paired, and its draws are recorded per scene; `none` turns it off."""
import numpy as np
import pytest

from datagen.geometry.cameras import intrinsics, look_at
from datagen.render.camera_noise import apply, vignetting
from datagen.spec.models import CameraNoiseSpec, CameraSpec, matrix

CAMERA = CameraSpec(name="cam0", width=256, height=256, fov_x_deg=50.0, K=matrix(intrinsics(256, 256, 50.0)),
                    world_to_camera=matrix(look_at((0, 0, 1), (0, 0, 0), (0, 1, 0))))


def _noise(**changes):
    values = dict(full_well=8000.0, read_noise=4.0, vignetting=0.0, bayer=False, seed=7)
    return CameraNoiseSpec(**{**values, **changes})


@pytest.mark.parametrize("bayer, saturation", [(False, 1.0), (True, 1.0), (False, 16.0)])
def test_added_variance_follows_the_poisson_gaussian_line(bayer, saturation):
    """saturation 16: the highlight shoulder's white, where the full well now sits (scene_dir/tone.py)."""
    noise = _noise(bayer=bayer)
    levels = np.array([0.02, 0.05, 0.1, 0.2, 0.4, 0.7]) * saturation
    variances = []
    for k, level in enumerate(levels):
        flat = np.full((256, 256, 3), level, np.float32)
        out = apply(flat, 1.0, CAMERA, noise.model_copy(update={"seed": k}), seed=k, saturation=saturation)
        variances.append(out[8:-8, 8:-8, 1].var())          # green: every other pixel is a raw sample with bayer
    slope, intercept = np.polyfit(levels, variances, 1)
    # the model: Var = s x / full_well + (s read_noise / full_well)^2; a bilinear demosaic averages neighbours,
    # so with bayer the green channel's variance is lower by a fixed factor: compare the line's shape there
    expected_slope = saturation / noise.full_well
    expected_intercept = (saturation * noise.read_noise / noise.full_well) ** 2
    if not bayer:
        assert abs(slope / expected_slope - 1) < 0.10, (slope, expected_slope)
        assert abs(intercept - expected_intercept) < 0.10 * expected_slope * levels[-1]
    else:
        assert slope > 0 and abs(intercept / slope - expected_intercept / expected_slope) < 0.02


def test_noise_is_seeded_and_pairs_share_it():
    image = np.random.default_rng(0).uniform(0.05, 0.4, (64, 64, 3)).astype(np.float32)   # below white at x2
    paired = image.copy()
    paired[:, :32] *= 0.5                                # a band over the left half only
    a = apply(image, 2.0, CAMERA, _noise(), seed=3)
    b = apply(image, 2.0, CAMERA, _noise(), seed=3)
    c = apply(paired, 2.0, CAMERA, _noise(), seed=3)
    assert np.array_equal(a, b)
    assert np.array_equal(a[:, 32:], c[:, 32:])         # where the pair agrees, the noise is the same
    assert not np.array_equal(a, apply(image, 2.0, CAMERA, _noise(), seed=4))
    assert abs(a.mean() / image.mean() - 1) < 0.01      # unbiased: exposure in, exposure out


def test_vignetting_darkens_corners_only():
    fall = vignetting(CAMERA, 1.0)
    assert fall[128, 128] == pytest.approx(1.0, abs=1e-3) and fall[0, 0] < 0.8
    assert np.all(vignetting(CAMERA, 0.0) == 1.0)


def test_recipe_draws_camera_noise_per_scene_or_none():
    from datagen.assets import load_catalog
    from datagen.layouts.scene import sample_scene

    from helpers import tiny_recipe

    catalog = load_catalog()
    a, b = (sample_scene(tiny_recipe(), catalog, 0, i).camera_noise for i in (0, 1))
    # the draws are the sensor's pixel; tiny_recipe renders 48x48 of the recipe's 256x256, so they are binned
    assert 6000 <= a.full_well / a.binning <= 12000 and 2 <= a.read_noise / a.binning**0.5 <= 6 and a != b
    off = tiny_recipe().model_copy(update={"camera": tiny_recipe().camera.model_copy(update={"sensor_noise": None})})
    assert sample_scene(off, catalog, 0, 0).camera_noise is None
    from datagen.recipe.models import parse_recipe

    data = tiny_recipe().model_dump(mode="json")
    data["camera"]["sensor_noise"] = "none"
    assert parse_recipe(data).camera.sensor_noise is None


def test_a_render_below_the_sensors_resolution_bins_its_noise():
    """--resolution at half the sensor's width and height: 4 sensor pixels per rendered one, so 4x the full well
    and 2x the read noise (relative noise halved, as downscaling the sensor's image halves it), and no mosaic."""
    from datagen.assets import load_catalog
    from datagen.layouts.scene import sample_scene

    from helpers import tiny_recipe

    catalog, recipe = load_catalog(), tiny_recipe()
    w, h = recipe.camera.sensor_noise.sensor_resolution
    assert (w, h) == (256, 256)             # scenes/tote.yaml's own camera, not tiny_recipe's 48x48 override
    recipe = recipe.with_overrides(resolution=(w, h))
    native = sample_scene(recipe, catalog, 0, 0).camera_noise
    binned = sample_scene(recipe.with_overrides(resolution=(w // 2, h // 2)), catalog, 0, 0).camera_noise
    assert native.binning == 1.0 and binned.binning == pytest.approx(4.0)
    assert binned.full_well == pytest.approx(4 * native.full_well)
    assert binned.read_noise == pytest.approx(2 * native.read_noise)
    assert binned.seed == native.seed
    assert native.bayer and not binned.bayer           # a 2 x 2 binned RGGB cell is a full-colour pixel
