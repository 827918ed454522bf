"""Lights: colour temperature changes colour, not brightness; the RGB fallback matches the spectral render;
illuminant SPDs have plausible colour temperatures; panels light the scene; the camera response is applied;
an HDRI folder gives a different HDRI per scene."""
import numpy as np
import pytest

from datagen.layouts.scene import sample_scene
from datagen.materials import spectra
from datagen.recipe.models import load_recipe
from datagen.recipe.resources import BUNDLED_HDRI_DIR, HDRI_LIBRARY_ENV, illuminants
from datagen.render.cie import cie_xyz
from datagen.render.load import load, render_rgb
from datagen.spec.models import EmissionSpec, EnvironmentSpec, PanelLightSpec, SphereLightSpec

from helpers import ROOT
from scenes_for_tests import analytic_spec, camera

DOWN = camera(eye=(0.0, 0.0, 0.6), target=(0.0, 0.0, 0.0), width=24, height=24, fov=40.0)
LUMA = np.array([0.2126, 0.7152, 0.0722])     # linear sRGB -> Y


def floor_lit_by(emission: EmissionSpec, catalog, *, response: str = "cie", panel: bool = False, tilt: float = 0.0,
                 image: bool = False):
    """A white floor under one light (no environment), seen from above; returns mean linear RGB (or the image)."""
    from datagen.materials.looks import diffuse

    spec = analytic_spec([DOWN], spp=16, light=True)
    lights = spec.lights.model_copy(update={
        "environment": EnvironmentSpec(type="constant", radiance=0.0),
        "sphere": None if panel else SphereLightSpec(position=(0.2, 0.1, 1.0), radius=0.08, emission=emission),
        "panels": (PanelLightSpec(center=(0.0, 0.0, 1.5), size=(0.8, 0.4), yaw_deg=30.0, tilt_deg=tilt,
                                  emission=emission),)
        if panel else ()})
    spec = spec.model_copy(update={"lights": lights, "floor": spec.floor.model_copy(update={"material": diffuse((0.8,) * 3)}),
                                   "render": spec.render.model_copy(update={"camera_response": response})})
    rgb = render_rgb(load(spec, catalog), 0)
    return rgb if image else rgb.reshape(-1, 3).mean(axis=0)


def blackbody(t, radiance=30.0):
    return EmissionSpec(spectrum="blackbody", radiance=radiance, temperature_k=t)


def test_colour_temperature_changes_colour_but_not_luminance(backend, catalog):
    rgb = {t: floor_lit_by(blackbody(t), catalog) for t in (2700, 4000, 6500)}
    red_over_blue = [rgb[t][0] / rgb[t][2] for t in (2700, 4000, 6500)]
    # measured: R/B = 10.0, 2.6, 1.0
    assert red_over_blue[0] > 2 * red_over_blue[1] and red_over_blue[1] > 2 * red_over_blue[2], red_over_blue
    assert 0.8 < red_over_blue[2] < 1.25, "6500 K is close to the sRGB white point"
    luminance = [float(rgb[t] @ LUMA) for t in (2700, 4000, 6500)]
    assert max(luminance) / min(luminance) < 1.05, luminance
    assert floor_lit_by(blackbody(4000, 60.0), catalog) @ LUMA == pytest.approx(2 * luminance[1], rel=0.02)


def test_rgb_variants_fall_back_to_the_spectrums_rgb(backend, catalog):
    import mitsuba as mi

    if "spectral" not in backend.variant:
        pytest.skip("needs a spectral variant to compare against")
    emissions = [blackbody(2700), EmissionSpec(spectrum="led_cool_white", radiance=30.0),
                 EmissionSpec(spectrum="fluorescent_triband", radiance=30.0)]
    spectral = [floor_lit_by(e, catalog) for e in emissions]
    rgb_variant = backend.variant.replace("spectral", "rgb")
    if rgb_variant not in mi.variants():
        pytest.skip(f"{rgb_variant} is not in this Mitsuba build")
    mi.set_variant(rgb_variant)
    try:
        fallback = [floor_lit_by(e, catalog) for e in emissions]
    finally:
        mi.set_variant(backend.variant)
    for s, f in zip(spectral, fallback):
        # same chromaticity and luminance within path-tracing noise and the RGB model of a white floor
        assert np.allclose(f / f.sum(), s / s.sum(), atol=0.02), (s, f)
        assert f @ LUMA == pytest.approx(s @ LUMA, rel=0.05)


def test_illuminant_models_have_their_stated_colour_temperatures(backend):
    expected = {"led_cool_white": 5550, "led_neutral_white": 4260, "led_warm_white": 3000,
                "fluorescent_triband": 4090, "fluorescent_cool_white": 4070}
    assert set(expected) == set(illuminants())
    for name, cct in expected.items():
        assert spectra.cct(spectra.spd(name), cie_xyz()) == pytest.approx(cct, abs=60), name
    for t in (2700, 5000, 6500):
        assert spectra.cct(spectra.planck(t), cie_xyz()) == pytest.approx(t, abs=10)
    # a normalised spectrum has exactly the luminance asked for
    assert spectra.xyz(spectra.normalised(spectra.spd("led_warm_white"), 7.0, cie_xyz()), cie_xyz())[1] == pytest.approx(7.0)


def test_ceiling_panels_light_the_floor(backend, catalog):
    warm = floor_lit_by(EmissionSpec(spectrum="led_warm_white", radiance=50.0), catalog, panel=True)
    cool = floor_lit_by(EmissionSpec(spectrum="led_cool_white", radiance=50.0), catalog, panel=True)
    assert warm @ LUMA > 0.05 and warm @ LUMA == pytest.approx(cool @ LUMA, rel=0.05)
    assert warm[0] / warm[2] > 1.5 * cool[0] / cool[2]


def test_a_panel_gives_the_irradiance_of_a_lambertian_rectangle(backend, catalog):
    """The mesh panel against the closed form: a rectangle of half sizes a, b at height h over the point below
    its centre gives E = 2 L sum over (X, Y) in ((a/h, b/h), (b/h, a/h)) of X / sqrt(1 + X^2) atan(Y / sqrt(1 + X^2))."""
    L, h, a, b = 50.0, 1.5, 0.4, 0.2
    E = 2 * L * sum(x / np.hypot(1, x) * np.arctan(y / np.hypot(1, x)) for x, y in ((a / h, b / h), (b / h, a / h)))
    floor = floor_lit_by(EmissionSpec(spectrum="led_neutral_white", radiance=L), catalog, panel=True) @ LUMA
    # the view spans +-0.22 m of the floor, where E falls by a few per cent off the centre
    assert floor == pytest.approx(0.8 * E / np.pi, rel=0.06)


def test_a_tilted_panel_throws_its_light_to_its_side(backend, catalog):
    """Tilt turns the face towards the panel's +y (yaw 30 deg: mostly world +y, the top of the image)."""
    img = floor_lit_by(EmissionSpec(spectrum="led_neutral_white", radiance=50.0), catalog, panel=True, tilt=40.0,
                       image=True) @ LUMA
    flat = floor_lit_by(EmissionSpec(spectrum="led_neutral_white", radiance=50.0), catalog, panel=True,
                        image=True) @ LUMA
    top, bottom = img[: img.shape[0] // 3].mean(), img[-img.shape[0] // 3:].mean()
    assert top > 1.1 * bottom and img.mean() < flat.mean()


def test_camera_response_is_applied_and_normalised(backend, catalog):
    import mitsuba as mi

    from datagen.render.emitters import film_dict
    from datagen.spec.models import RenderSpec

    if "spectral" not in backend.variant:
        pytest.skip("a spectral film needs a spectral variant")
    render = RenderSpec(spp=16, max_depth=2, exposure=1.0, seed=0, camera_response="industrial_rgb")
    scene = mi.load_dict({"type": "scene", "integrator": {"type": "path"},
                          "env": {"type": "constant", "radiance": {"type": "spectrum", "value": 1.0}},
                          "sensor": {"type": "perspective", "film": film_dict(render, 8, 8)}})
    flat = np.array(mi.render(scene, spp=64), dtype=np.float64)[..., :3].reshape(-1, 3).mean(axis=0)
    assert np.allclose(flat, 1.0, atol=0.03), flat    # equal-energy white reads (1, 1, 1)
    warm = floor_lit_by(blackbody(3000), catalog, response="industrial_rgb")
    cie = floor_lit_by(blackbody(3000), catalog)
    assert not np.allclose(warm / warm.sum(), cie / cie.sum(), atol=0.02), "the sensor sees colour differently"


def test_an_hdri_folder_gives_each_scene_one_of_its_files(catalog, monkeypatch):
    monkeypatch.delenv(HDRI_LIBRARY_ENV, raising=False)   # library:* is then the bundled set
    recipe = load_recipe(ROOT / "scenes" / "tote_hdri.yaml")
    files = {sample_scene(recipe, catalog, 0, i).lights.environment.path for i in range(20)}
    bundled = {f"bundled:{p.name}" for p in BUNDLED_HDRI_DIR.glob("*.hdr")}
    assert len(bundled) == 3 and files == bundled, files    # 20 scenes draw every one of the three


def test_sky_and_studio_environments_render(backend, catalog):
    from datagen.layouts.lighting import _sky, _studio

    base = analytic_spec([DOWN], spp=4)
    for kind, params in (("sky", _sky(np.random.default_rng(0))), ("studio", _studio(np.random.default_rng(0)))):
        env = EnvironmentSpec(type=kind, radiance=1.0, seed=3, params=params, rotation_deg=40.0)
        spec = base.model_copy(update={"lights": base.lights.model_copy(update={"environment": env})})
        rgb = render_rgb(load(spec, catalog), 0)
        assert np.isfinite(rgb).all() and rgb.mean() > 0.05, kind
