"""Material families, their sampling and the procedural textures and environments: no Mitsuba."""
import json

import numpy as np
import pytest
import yaml

from datagen.layouts.scene import sample_scene
from datagen.materials.families import sample_family
from datagen.materials.textures import environment_image, fractal_noise, height_map, normal_map, texture_image
from datagen.recipe.families import (
    CLASS_IDS,
    COLOUR_KEY,
    NEUTRAL_METALS,
    TEXTURE_KINDS,
    TEXTURELESS_ALBEDO,
    family_names,
    load_family,
    values_of,
)

from helpers import tiny_recipe

FAMILIES = ("diffuse", "specular", "transparent", "soft_plastic", "hard_plastic")


def test_the_five_families_are_bundled_with_their_classes():
    assert set(FAMILIES) <= set(family_names())
    assert {load_family(f).material_class for f in FAMILIES} == set(CLASS_IDS)


@pytest.mark.parametrize("name", FAMILIES)
def test_every_sampled_parameter_stays_within_its_range(name):
    family = load_family(name)
    rng = np.random.default_rng(1)
    seen_variants = set()
    for k in range(400):
        m = sample_family(family, rng, has_appearance=k % 2 == 0)
        cfg = family.variants[m.variant]
        seen_variants.add(m.variant)
        assert m.family == name and m.material_class == family.class_id
        assert m.bsdf["type"] == cfg.bsdf
        for key, param in cfg.params.items():
            assert _within(m.bsdf[key], param), (key, m.bsdf[key])
        colour_key = COLOUR_KEY.get(cfg.bsdf)
        if colour_key is not None:
            c = m.bsdf[colour_key]
            assert c in ("asset", "texture") or all(cfg.colour.range[0] <= x <= cfg.colour.range[1] for x in c)
            assert (c == "texture") == (m.texture is not None)
            if c == "asset":
                assert k % 2 == 0, "an object without its own look never gets the asset colour"
        if m.texture is not None:
            assert m.texture.kind in cfg.texture.kinds
            assert _within(m.texture.uv_scale, cfg.texture.uv_scale)
        if "specular_transmittance" in m.bsdf:
            assert all(cfg.tint.range[0] <= x <= cfg.tint.range[1] for x in m.bsdf["specular_transmittance"])
        if cfg.haze is not None:
            assert _within(m.haze, cfg.haze) and _within(m.haze_alpha, cfg.haze_alpha)
        if m.bump is not None:
            assert _within(m.bump.tilt_deg, cfg.bump.tilt_deg) and _within(m.bump.params["frequency"], cfg.bump.frequency)
    assert seen_variants == set(family.variants)


def test_sampling_is_reproducible_from_the_seed():
    family = load_family("specular")
    draw = lambda seed: [sample_family(family, np.random.default_rng(seed)).model_dump() for _ in range(20)]
    assert draw(5) == draw(5)
    assert draw(5) != draw(6)


def test_scenes_are_reproducible_and_draw_many_distinct_materials(catalog):
    recipe = tiny_recipe()
    materials, looks = [], []
    for i in range(100):
        spec = sample_scene(recipe, catalog, 0, i)
        assert spec == sample_scene(recipe, catalog, 0, i)
        materials += [o.material for o in spec.items()]
        looks += [(o.asset_id, json.dumps(o.material.model_dump(mode="json"), sort_keys=True)) for o in spec.items()]
    # a material that takes its colour from the asset's print looks as distinct as the products it is on
    distinct = set(looks)
    classes = [m.material_class for m in materials]
    # tote.yaml: 3-6 items per scene, class uniform over diffuse / specular / transparent
    assert len(distinct) >= 0.95 * len(materials) >= 0.95 * 300
    for c in (1, 2, 3):
        assert 0.25 < classes.count(c) / len(classes) < 0.42
    with_texture = sum(m.texture is not None for m in materials)
    with_bump = sum(m.bump is not None for m in materials)
    assert with_texture > 0.05 * len(materials) and with_bump > 0.15 * len(materials)


def test_textureless_removes_texture_and_colour_from_non_transparent_items(catalog):
    recipe = tiny_recipe()
    flat = recipe.model_copy(update={"objects": recipe.objects.model_copy(update={"textureless": True})})
    n_glass = 0
    for i in range(30):
        textured, plain = sample_scene(recipe, catalog, 0, i), sample_scene(flat, catalog, 0, i)
        for a, b in zip(textured.items(), plain.items()):
            assert b.material.texture is None
            if b.material_class in (1, 2):
                key = COLOUR_KEY.get(b.material.bsdf["type"])
                if key:
                    assert b.material.bsdf[key] == list(TEXTURELESS_ALBEDO)
                if "material" in b.material.bsdf:
                    assert b.material.bsdf["material"] in NEUTRAL_METALS
            else:
                n_glass += 1
                assert b.material == a.material, "transparent items are left as they were"
            assert b.pose == a.pose and b.asset_id == a.asset_id
    assert n_glass > 0


def test_bad_family_file_names_file_and_key(tmp_path):
    bad = {"name": "brass", "material_class": "specular",
           "variants": {"polished": {"bsdf": "roughconductor", "params": {"alpha": {"uniform": [0.1, 2.0]}}}}}
    (tmp_path / "brass.yaml").write_text(yaml.safe_dump(bad))
    with pytest.raises(ValueError, match=r"brass.yaml: variants.polished: alpha: values must be numbers in \[0.0, 1.0\]"):
        load_family("brass", tmp_path)
    bad["variants"]["polished"]["params"] = {"material": {"choice": ["Al", "Brass"]}}
    (tmp_path / "brass.yaml").write_text(yaml.safe_dump(bad))
    with pytest.raises(ValueError, match=r"material: \['Brass'\] not allowed"):
        load_family("brass", tmp_path)
    bad["variants"]["polished"] = {"bsdf": "roughconductor", "colour": {"random": 1}}
    (tmp_path / "brass.yaml").write_text(yaml.safe_dump(bad))
    with pytest.raises(ValueError, match="roughconductor has no colour"):
        load_family("brass", tmp_path)
    with pytest.raises(ValueError, match="unknown material family 'wood'"):
        load_family("wood", tmp_path)


@pytest.mark.parametrize("kind", TEXTURE_KINDS)
def test_procedural_textures_are_seeded_tileable_and_in_range(kind):
    params = {"colours": [[0.9, 0.1, 0.1], [0.1, 0.1, 0.9], [0.9, 0.9, 0.2]], "frequency": 6.0, "direction": [1, 1],
              "duty": 0.5, "grain": 0.1}
    img = texture_image(kind, params, seed=4, size=128)
    assert img.shape == (128, 128, 3) and img.dtype == np.float32
    assert 0 <= img.min() and img.max() <= 1 and img.std() > 0.05
    assert np.array_equal(img, texture_image(kind, params, seed=4, size=128))
    if kind != "label":   # the label is a printed sheet, not a repeating pattern
        # across the seam the pattern changes no more than between any two neighbouring texels inside it
        seam = np.abs(img[:, 0] - img[:, -1])
        assert (seam <= np.abs(np.diff(img, axis=1)).max(axis=1) + 0.02).all()
    if kind == "noise":
        assert np.abs(img[:, 0] - img[:, -1]).mean() < 3 * np.abs(np.diff(img, axis=1)).mean()


def test_noise_is_tileable_and_normal_maps_have_the_requested_tilt():
    rng = np.random.default_rng(0)
    n = fractal_noise(rng, 128, 8.0)
    assert abs(n[:, 0] - n[:, -1]).mean() < 2 * abs(n[:, 1:] - n[:, :-1]).mean()
    for tilt in (2.0, 10.0, 25.0):
        normals = normal_map(height_map({"frequency": 12.0}, 1, 128), tilt) * 2 - 1
        assert np.allclose(np.linalg.norm(normals, axis=-1), 1, atol=1e-5)
        angle = np.degrees(np.arccos(normals[..., 2]))
        rms = np.degrees(np.arctan(np.sqrt(np.mean(np.tan(np.radians(angle)) ** 2))))
        assert abs(rms - tilt) < 0.05 * tilt


@pytest.mark.parametrize("kind", ["sky", "studio"])
def test_procedural_environments_have_unit_mean_and_are_seeded(kind):
    from datagen.layouts.lighting import _sky, _studio

    params = (_sky if kind == "sky" else _studio)(np.random.default_rng(2))
    img = environment_image(kind, params, seed=9)
    theta = (np.arange(img.shape[0]) + 0.5) / img.shape[0] * np.pi
    w = np.sin(theta)[:, None, None]
    assert abs((img * w).sum() / (3 * w.sum() * img.shape[1]) - 1.0) < 1e-4
    assert img.min() >= 0 and img.max() > 2.0      # a sun or softboxes stand out
    assert np.array_equal(img, environment_image(kind, params, seed=9))




def _within(value, param) -> bool:
    names, numeric = values_of(param)
    if names:
        return value in names
    return numeric[0] - 1e-12 <= value <= numeric[1] + 1e-12


