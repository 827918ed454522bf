"""Wavelengths drawn from the lamps (render/wavelengths.py, through render/loop.py): the density is a proper
density that keeps every wavelength reachable, the image keeps its expected value, and a fluorescent lamp's
lines stop making colour noise."""
from __future__ import annotations

import numpy as np
import pytest

from datagen.spec.models import EmissionSpec, EnvironmentSpec, LightsSpec, PanelLightSpec

WIDTH, HEIGHT = 48, 32


@pytest.fixture(scope="module")
def spectral_jit(backend):
    if backend.variant.startswith("scalar") or not backend.variant.endswith("spectral"):
        pytest.skip("lamp-drawn wavelengths need a spectral JIT variant")
    return backend


def _lights(spectrum: str = "fluorescent_triband") -> LightsSpec:
    panel = PanelLightSpec(center=(0.0, 0.0, 2.0), size=(1.2, 0.3), yaw_deg=0.0,
                           emission=EmissionSpec(spectrum=spectrum, radiance=8.0))
    return LightsSpec(environment=EnvironmentSpec(type="constant", radiance=0.2), panels=(panel,))


def _scene(lights: LightsSpec):
    """A checkered floor and a glass ball under one ceiling panel (datagen's own panel and emission dicts), with a
    dim grey environment: light from the lamp, directly and through the glass, and light of another colour."""
    import mitsuba as mi

    from datagen.render.emitters import panel_dict
    from datagen.render.objects import to_objects

    panel = to_objects({"panel": panel_dict(lights.panels[0], "panel")})["panel"]
    return mi.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 8},
        "sensor": {"type": "perspective", "fov": 60, "sampler": {"type": "multijitter"},
                   "film": {"type": "hdrfilm", "width": WIDTH, "height": HEIGHT, "pixel_format": "rgb",
                            "rfilter": {"type": "box"}},
                   "to_world": mi.ScalarTransform4f().look_at([0, -2.2, 1.6], [0, 0, 0.2], [0, 0, 1])},
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [0.2, 0.25, 0.3]}},
        "panel": panel,
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale([3, 3, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard",
                                                              "color0": {"type": "rgb", "value": [0.7, 0.2, 0.1]},
                                                              "color1": {"type": "rgb", "value": [0.1, 0.5, 0.7]}}}},
        "ball": {"type": "sphere", "center": [0.0, 0.0, 0.4], "radius": 0.35, "bsdf": {"type": "dielectric"}},
    })


def test_the_density_integrates_to_one_keeps_every_wavelength_and_follows_the_lines(spectral_jit):
    from datagen.render.wavelengths import GRID, LAMP_SHARE, film_density, lamp_density

    film = film_density()
    density = lamp_density(_lights(), film).values
    integral = ((density[1:] + density[:-1]) / 2 * np.diff(GRID)).sum()
    assert abs(integral - 1) < 1e-9
    film_normalised = film / ((film[1:] + film[:-1]) / 2 * np.diff(GRID)).sum()
    assert np.all(density >= (1 - LAMP_SHARE) * film_normalised - 1e-12)
    # the triband's visible lines (436, 545, 611 nm, a few nm wide) hold most of the lamp half: measured 0.41 of the
    # whole density within 6 nm of them, against 0.12 for the film's own density
    near = np.zeros_like(GRID, dtype=bool)
    for line in (436.0, 545.0, 611.0):
        near |= np.abs(GRID - line) <= 6
    assert density[near].sum() > 0.35 and film_normalised[near].sum() < 0.15


def test_lamps_without_a_spectrum_leave_the_films_density(spectral_jit):
    from datagen.render.wavelengths import film_density, lamp_density

    assert lamp_density(_lights("rgb"), film_density()) is None
    assert lamp_density(LightsSpec(environment=EnvironmentSpec(type="constant")), film_density()) is None


def test_lamp_wavelengths_keep_the_image_and_cut_the_triband_noise(spectral_jit):
    from datagen.render.loop import render_film
    from datagen.render.wavelengths import film_density, lamp_density

    lights = _lights()
    scene = _scene(lights)
    sensor = scene.sensors()[0]
    density = lamp_density(lights, film_density())
    film_a, film_b = (render_film(scene, sensor, 25, seed) for seed in (1, 2))
    lamp_a, lamp_b = (render_film(scene, sensor, 25, seed, density) for seed in (1, 2))

    def rel_var(a, b):     # relMSE of one render, from two independent ones
        return float(((a - b) ** 2 / 2 / (((a + b) / 2) ** 2 + 0.01)).mean())

    # measured at 32 spp: 0.0129 with the film's density, 0.0060 with the lamps' (256 spp: 2.7x lower)
    film_noise, lamp_noise = rel_var(film_a, film_b), rel_var(lamp_a, lamp_b)
    assert lamp_noise < film_noise / 1.6, (film_noise, lamp_noise)
    # the same expected image: means per channel within 1 % of 512 spp drawn from the film's density (measured
    # 0.2 % at 256 spp each)
    film_mean = render_film(scene, sensor, 512, 3).mean(axis=(0, 1))
    lamp_mean = render_film(scene, sensor, 256, 4, density).mean(axis=(0, 1))
    assert np.all(np.abs(lamp_mean / film_mean - 1) < 0.01), (film_mean, lamp_mean)
