"""The bands-alone passes `datagen overlay` composites with (datagen/render/sheets.py): physically known values."""
import numpy as np
import pytest

from datagen.geometry.cameras import intrinsics
from datagen.overlay.placement import camera_pose
from datagen.render.sheets import haze_lobe, render_sheets
from datagen.spec.models import BarrierSpec, CameraSpec, EnvironmentSpec, LightsSpec, MaterialSpec, RenderSpec, matrix

W, H, HEIGHT = 48, 36, 1.2


def clear_band(haze=None, alpha=None):
    material = MaterialSpec(family="soft_plastic", material_class=4, haze=haze, haze_alpha=alpha,
                            bsdf={"type": "thindielectric", "int_ior": 1.5, "ext_ior": 1.0})
    return BarrierSpec(instance_id=1, kind="elastic_band", ignored=True, semantic_id=2, material_class=4,
                       material=material, params={"start": [-2.0, 0.5, HEIGHT], "end": [2.0, 0.5, HEIGHT],
                                                  "width": 0.12, "thickness": 0.001, "sag": 0.0, "bow": 0.0,
                                                  "twist_deg": 0.0})


def test_a_clear_band_in_a_uniform_world_transmits_fresnel_and_reflects_the_rest(backend):
    """A lossless slab seen head-on: T = (1 - R) / (1 + R) with R = ((n - 1) / (n + 1))^2, and under a uniform
    environment of radiance 1 it reflects the rest, T + L = 1."""
    camera = CameraSpec(name="cam0", width=W, height=H, fov_x_deg=40.0, K=matrix(intrinsics(W, H, 40.0)),
                        world_to_camera=matrix(camera_pose(HEIGHT)))
    lights = LightsSpec(environment=EnvironmentSpec(type="constant", radiance=1.0))
    render = RenderSpec(spp=32, max_depth=8, exposure=1.0, seed=0)
    passes = render_sheets((clear_band(),), lights, camera, render, backdrop_z=2.0)
    band = passes.band_id == 1
    assert band.sum() > 200 and np.allclose(passes.band_z[band], 0.5, atol=1e-4)
    core = band & np.roll(band, 2, 0) & np.roll(band, -2, 0)        # away from the filter's edge blend
    R = ((1.5 - 1) / (1.5 + 1)) ** 2
    T, L = passes.transmittance[core].mean(0), passes.light[core].mean(0)
    assert T == pytest.approx(np.full(3, (1 - R) / (1 + R)), abs=0.01)
    assert T + L == pytest.approx(np.ones(3), abs=0.01)
    assert (passes.transmittance[~band] == 1).all() and (passes.light[~band] == 0).all()


def test_the_hazy_lobe_spreads_with_roughness_and_a_clear_band_has_none(backend):
    assert haze_lobe(clear_band().material).share == 0
    smooth, rough = (haze_lobe(clear_band(0.4, a).material) for a in (0.1, 0.4))
    assert 0 < smooth.share < 0.4 and smooth.share == pytest.approx(rough.share, abs=0.02)
    assert 0 < smooth.sigma_rad < rough.sigma_rad
