"""datagen_path converges to the same image as stock `path` (a Z-test per pixel block at a family-wise false-positive
rate fixed in advance), can fail that test, and is far less noisy behind a thin sheet."""
import math
from statistics import NormalDist

import numpy as np
import pytest

RUNS, SPP, SIZE, BLOCK = 16, 256, 32, 4
ALPHA = 1e-3            # family-wise false-positive rate of the equality test, fixed before looking at data


def barrier_scene(integrator: str, sheet_ior: float = 1.5, light_size: float = 0.15):
    """A diffuse floor and box under a tinted thin sheet, lit by a rectangle light and a dim sky."""
    import mitsuba as mi

    from datagen.render.integrator import register

    register()
    T = mi.ScalarTransform4f
    return mi.load_dict({
        "type": "scene", "integrator": {"type": integrator, "max_depth": 12, "rr_depth": 8},
        "floor": {"type": "rectangle", "to_world": T().scale(0.6),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.6, 0.55, 0.5]}}},
        "box": {"type": "cube", "to_world": T().translate([0.05, 0.0, 0.04]).scale(0.04),
                "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.2, 0.5, 0.7]}}},
        "sheet": {"type": "rectangle", "to_world": T().translate([0, 0, 0.15]).scale(0.25),
                  "bsdf": {"type": "thindielectric", "int_ior": sheet_ior,
                           "specular_transmittance": {"type": "rgb", "value": [0.9, 0.95, 0.85]}}},
        "light": {"type": "rectangle", "to_world": T().translate([0.1, 0.1, 0.8]).rotate([1, 0, 0], 180).scale(light_size),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 20.0 * (0.15 / light_size) ** 2}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": 0.1}},
        "sensor": {"type": "perspective", "fov": 45,
                   "to_world": T().look_at(origin=[0, -0.5, 0.6], target=[0, 0, 0.03], up=[0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": SIZE, "height": SIZE, "pixel_format": "rgb"}},
    })


def runs(scene, seed0: int) -> np.ndarray:
    """RUNS independent renders (distinct seeds), as block means: RUNS x B x B x 3."""
    import mitsuba as mi

    images = np.array([np.array(mi.render(scene, spp=SPP, seed=seed0 + k), dtype=np.float64)[..., :3]
                       for k in range(RUNS)])
    b = SIZE // BLOCK
    return images.reshape(RUNS, b, BLOCK, b, BLOCK, 3).mean(axis=(2, 4))


def block_z(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Welch z of the block means of two sets of independent runs."""
    se = np.sqrt(a.var(0, ddof=1) / len(a) + b.var(0, ddof=1) / len(b))
    return (a.mean(0) - b.mean(0)) / np.maximum(se, 1e-12)


def critical_z(n_tests: int) -> float:
    """Bonferroni: P(any |z| > z_crit) <= ALPHA under the null that both integrators have the same mean."""
    return NormalDist().inv_cdf(1 - ALPHA / (2 * n_tests))


@pytest.fixture(scope="module")
def stock(backend):
    return runs(barrier_scene("path"), 1000)


def test_datagen_path_converges_to_stock_path(stock):
    z = block_z(runs(barrier_scene("datagen_path"), 2000), stock)
    assert np.abs(z).max() < critical_z(z.size), (np.abs(z).max(), critical_z(z.size))


def test_the_equality_test_catches_a_2_percent_darker_sheet(stock):
    """Power check: a sheet of IOR 1.7 transmits about 2 % less than one of 1.5; the same test must reject it."""
    z = block_z(runs(barrier_scene("datagen_path", sheet_ior=1.7), 3000), stock)
    assert np.abs(z).max() > critical_z(z.size)


def test_light_behind_the_sheet_is_far_less_noisy(backend):
    import mitsuba as mi

    def variance(integrator):
        scene = barrier_scene(integrator, light_size=0.04)     # a small, bright bulb: the hard case for `path`
        images = np.array([np.array(mi.render(scene, spp=16, seed=k), dtype=np.float64)[..., :3] for k in range(8)])
        centre = images[:, 10:22, 10:22]          # floor and box seen through the sheet
        return centre.var(axis=0, ddof=1).mean()

    assert variance("datagen_path") * 5 < variance("path")


def test_auto_picks_datagen_path_only_for_scenes_with_thin_sheets(backend, catalog):
    from datagen.render.scene_dict import build_scene_dict
    from datagen.spec.models import MaterialSpec

    from scenes_for_tests import analytic_spec, camera, sphere

    cam = camera(eye=(0, 0, 0.6), target=(0, 0, 0))
    plain = analytic_spec([cam], objects=[sphere(1, (0, 0, 0.05), 0.05)])
    film = MaterialSpec(family="soft_plastic", material_class=4, bsdf={"type": "thindielectric", "int_ior": 1.45})
    wrapped = analytic_spec([cam], objects=[sphere(1, (0, 0, 0.05), 0.05, material_class=4)
                                            .model_copy(update={"material": film})])
    assert build_scene_dict(plain, catalog)[0]["integrator"]["type"] == "path"
    assert build_scene_dict(wrapped, catalog)[0]["integrator"]["type"] == "datagen_path"
    forced = plain.model_copy(update={"render": plain.render.model_copy(update={"integrator": "datagen_path"})})
    assert build_scene_dict(forced, catalog)[0]["integrator"]["type"] == "datagen_path"
    assert math.isfinite(critical_z(192)) and 4.4 < critical_z(192) < 4.7
