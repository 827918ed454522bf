"""The concrete floor (materials/floor_textures.py): textured around the drawn colour, seamless so it can repeat,
with the local contrast a stereo matcher needs; choosing it changes nothing else in a scene."""
import numpy as np
import pytest

from datagen.layouts.scene import sample_scene
from datagen.materials.floor_textures import concrete_image, concrete_material, linear_to_srgb
from datagen.materials.textures import srgb_to_linear

from helpers import tiny_recipe


@pytest.fixture(scope="module")
def tile():
    material = concrete_material((0.3, 0.3, 0.3), np.random.default_rng(3), half_extent=5.0)
    return material, concrete_image(material.texture.params, material.texture.seed, 512)


def test_concrete_keeps_the_floors_colour_and_has_texture(tile):
    material, img = tile
    base = srgb_to_linear(material.texture.params["colours"][0])
    assert np.allclose(base, 0.3, atol=1e-6)
    stains = 1 - material.texture.params["stains"] * 0.5       # stains darken a small share of the floor
    assert stains * 0.85 * 0.3 < img.mean() < 1.05 * 0.3
    # grain: neighbouring pixels 1-2 mm apart differ, so a matcher sees texture at any working distance
    fine = np.abs(np.diff(img[..., 1], axis=1)).mean() / img[..., 1].mean()
    assert 0.01 < fine < 0.2
    assert material.texture.uv_scale == pytest.approx(10.0)      # 1 m tiles over the 10 m floor


def test_concrete_is_seamless(tile):
    _, img = tile
    g = img[..., 1]
    across_seam = np.abs(g[:, 0] - g[:, -1]).mean()
    inside = np.abs(g[:, 1] - g[:, 0]).mean()
    assert across_seam < 1.5 * inside
    assert np.abs(g[0] - g[-1]).mean() < 1.5 * np.abs(g[1] - g[0]).mean()


def test_the_floor_look_changes_nothing_else(catalog):
    plain = tiny_recipe()
    concrete = plain.model_copy(update={"floor": plain.floor.model_copy(update={"look": "concrete"})})
    a, b = (sample_scene(r, catalog, 0, 2) for r in (plain, concrete))
    assert a.floor.material.texture is None and b.floor.material.texture.kind == "concrete"
    assert b.floor.material.texture.params["colours"][0] == pytest.approx(linear_to_srgb(a.floor.material.bsdf["reflectance"]))
    assert a.objects == b.objects and a.cameras == b.cameras and a.lights == b.lights
