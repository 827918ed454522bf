"""`datagen overlay`'s physical check: datagen's own shelf render without bands taken as the "photo", the scene's
own bands (from its scene.json) composited over it with its depth and camera, compared with datagen's render of
the same scene with the bands."""
import json
import os

import numpy as np
import pytest
import yaml

from datagen.layouts.scene import sample_scene
from datagen.overlay.photos import linear
from datagen.overlay.pipeline import overlay_views
from datagen.physics.settle import settle
from datagen.recipe.models import parse_recipe
from datagen.run.pipeline import render_spec
from datagen.scene_dir.imageio import read_exr, read_png, to_srgb8
from datagen.scene_dir.writer import write_scene
from datagen.spec.models import CameraSpec, SceneSpec

from helpers import ROOT

# both the scene and the overlay; CHECK_SPP=256 gives docs' figures with less of the path tracer's noise in them
CHECK_SPP = int(os.environ.get("CHECK_SPP", 64))


def check_recipe():
    """scenes/shelf.yaml, small and undenoised (the raw path tracer on both sides), one bay, three bands."""
    data = yaml.safe_load((ROOT / "scenes" / "shelf.yaml").read_text())
    data["camera"].update(resolution=[96, 80], sensor_noise="none")   # the raw radiance: compositing, not noise
    # PNG = sRGB(e x radiance): invertible; Mitsuba's own loop, the same spp everywhere, as the overlay renders
    data["render"].update(spp=CHECK_SPP, denoise="none", tone="clip", barrier_spp_factor=1)
    data["shelf"]["bins"].update(bays=1, rows=1)
    data["shelf"]["bands"]["count"] = 3
    data["shelf"]["empty_probability"] = 0.0
    data["shelf"]["view"]["distance"] = 0.6
    return parse_recipe(data, "overlay-check")


@pytest.fixture(scope="module")
def rendered(backend, catalog, tmp_path_factory):
    recipe = check_recipe()
    spec = settle(sample_scene(recipe, catalog, 3, 0), recipe.physics, catalog)
    return write_scene(tmp_path_factory.mktemp("shelf"), render_spec(spec, catalog))


def test_overlay_of_the_scenes_own_bands_matches_its_render(rendered):
    spec = SceneSpec.from_json((rendered / "scene.json").read_text())
    exposure = spec.render.exposure
    view = rendered / spec.views[0]
    camera = CameraSpec.model_validate({**json.loads((view / "camera.json").read_text()), "name": spec.views[0]})
    photo, with_bands = read_png(view / "rgb_nobarrier.png"), read_png(view / "rgb.png")
    depth = read_exr(view / "depth.exr")["Z"]
    mask = read_png(view / "barrier_mask.png").astype(bool)
    assert mask.sum() > 200, f"the bands cover only {mask.sum()} pixels"

    done = overlay_views(linear(photo) / exposure, depth, camera, spec.barriers, spec.lights, spec.render, behind=0.3)
    out = to_srgb8(done.rgb, exposure)
    # the same pixel-centre rays find the same bands
    assert (done.mask == mask).mean() > 0.995
    # outside the bands the photo is left exactly as it was
    assert np.array_equal(out[~done.mask], photo[~done.mask])
    inside = mask & done.mask
    error = np.abs(out[inside].astype(float) - with_bands[inside]).mean()
    contrast = np.abs(with_bands[inside].astype(float) - photo[inside]).mean()
    signed = (out[inside].astype(float) - with_bands[inside]).mean()   # what compositing leaves out, as a bias
    print(f"\nphysical check: inside barrier_mask ({inside.sum()} px) mean |overlay - rgb| = {error:.2f} / 255, the "
          f"bands' own contrast mean |rgb - rgb_nobarrier| = {contrast:.2f} / 255, ratio {error / contrast:.3f}, "
          f"mean overlay - rgb = {signed:+.2f}")
    assert contrast > 5, "the bands barely change the image: no check"
    # per pixel, the error is mostly Monte Carlo noise (x0.7 from 64 to 256 spp); its bias is the part left out
    assert error < 0.4 * contrast
    assert abs(signed) < 0.2 * contrast


def test_the_command_places_bands_before_a_rendered_photos_depth(rendered, tmp_path):
    """`datagen overlay` on a folder holding a render as a photo, its depth (EXR, m) and its camera.json as K.json:
    the bands hang their front gap before the nearest surface under them, depth.exr is the given depth."""
    from click.testing import CliRunner

    from datagen.cli.main import main

    photos, depth_dir = tmp_path / "photos", tmp_path / "depth"
    photos.mkdir()
    depth_dir.mkdir()
    view = rendered / "left"
    (photos / "shelf.png").write_bytes((view / "rgb_nobarrier.png").read_bytes())
    (depth_dir / "shelf.exr").write_bytes((view / "depth.exr").read_bytes())
    recipe = yaml.safe_load((ROOT / "scenes" / "overlay.yaml").read_text())
    recipe.update(recipe=str(ROOT / "scenes" / "shelf.yaml"), render={"spp": 4})
    (tmp_path / "overlay.yaml").write_text(yaml.safe_dump(recipe))
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["overlay", str(photos), str(out), "--depth", str(depth_dir), "--intrinsics",
                                       str(view / "camera.json"), "--recipe", str(tmp_path / "overlay.yaml")])
    assert result.exit_code == 0, result.output
    scene = out / "scenes" / "000000"
    given = read_exr(view / "depth.exr")["Z"]
    assert np.array_equal(read_exr(scene / "cam0" / "depth.exr")["Z"], given)
    spec = json.loads((scene / "scene.json").read_text())
    assert spec["overlay"]["depth"] == ["shelf.exr"]
    for band in spec["overlay"]["bands"].values():
        assert band["nearest"] is not None and band["distance"] == pytest.approx(band["nearest"] - band["front_gap"])
    mask = read_png(scene / "cam0" / "barrier_mask.png").astype(bool)
    first = read_exr(scene / "cam0" / "depth_first.exr")["Z"]
    known = mask & (given > 0)      # depth 0: no surface there (the environment seen past the shelf)
    assert mask.sum() > 50 and known.sum() > 10 and (first[mask] > 0).all()
    assert (first[known] < given[known]).all() and np.array_equal(first[~mask], given[~mask])
