"""More samples where bands are seen (render/barrier_samples.py): the grown mask is exactly barrier_mask plus a
square border, the extra pass lands only in the chosen pixels, the counts map says what each pixel took, and the
image stays unbiased there."""
from __future__ import annotations

import numpy as np
import pytest

from datagen.render.barrier_samples import barrier_pixels
from helpers import box_hdrfilm, top_down_sensor

WIDTH, HEIGHT = 40, 24


def test_barrier_pixels_grow_the_mask_by_a_square_border_and_stop_at_the_image_edge():
    mask = np.zeros((20, 30), np.uint8)
    mask[10, 5] = 1
    mask[0, 29] = 1
    grown = barrier_pixels(mask, border=3)
    expected = np.zeros((20, 30), bool)
    expected[7:14, 2:9] = True
    expected[0:4, 26:30] = True            # clipped by the top and right edges, nothing wrapped round
    assert np.array_equal(grown, expected)
    assert not barrier_pixels(np.zeros((5, 5), np.uint8)).any()


@pytest.fixture(scope="module")
def jit(backend):
    if backend.variant.startswith("scalar"):
        pytest.skip("the pixel-list render loop is written for the JIT variants")
    return backend


def _scene():
    """A checkered floor under a glossy ball and a large light: plain noise, no heavy tails."""
    import mitsuba as mi

    return mi.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 6},
        "sensor": top_down_sensor(box_hdrfilm(WIDTH, HEIGHT)),
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [0.4, 0.4, 0.4]}},
        "light": {"type": "sphere", "center": [-1.2, 0, 2.5], "radius": 0.4,
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [60, 60, 60]}}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale([3, 3, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard"}}},
        "ball": {"type": "sphere", "center": [-1.0, 0, 0.5], "radius": 0.45, "bsdf": {"type": "roughplastic"}},
    })


def test_extra_samples_land_only_in_the_chosen_pixels_and_keep_them_unbiased(jit):
    from datagen.render.barrier_samples import render_with_barrier_samples
    from datagen.render.loop import render_film, samples_taken

    scene = _scene()
    sensor = scene.sensors()[0]
    chosen = np.zeros((HEIGHT, WIDTH), bool)
    chosen[:, : WIDTH // 2] = True
    image, counts = render_with_barrier_samples(scene, sensor, 8, 4, chosen, seed=3)
    plain = render_film(scene, sensor, 8, 3)
    # outside: the first pass alone, the same samples as a plain render with that seed
    assert np.array_equal(image[~chosen], plain[~chosen])
    taken = samples_taken(sensor, 8)
    assert set(np.unique(counts[~chosen])) == {taken} and set(np.unique(counts[chosen])) == {4 * taken}
    # inside: the mean of 32 samples, unbiased against 1024 independent ones, and less noisy than 8
    reference = render_film(scene, sensor, 1024, 11).astype(np.float64)
    error = ((image - reference) ** 2).mean(axis=-1)
    plain_error = ((plain - reference) ** 2).mean(axis=-1)
    assert error[chosen].mean() < 0.5 * plain_error[chosen].mean()
    assert abs(image[chosen].mean() / reference[chosen].mean() - 1) < 0.02


def test_recipes_name_what_barrier_samples_cannot_go_with():
    from pydantic import ValidationError

    from helpers import tiny_recipe

    render = tiny_recipe().render
    for bad, words in (({"barrier_spp_factor": 3, "target_error": 0.01}, "set one of them"),
                       ({"barrier_spp_factor": 0}, "greater than or equal to 1")):
        with pytest.raises(ValidationError, match=words):
            type(render).model_validate({**render.model_dump(), **bad})
