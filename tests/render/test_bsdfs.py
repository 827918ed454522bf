"""datagen's blend (render/bsdfs.py): a hazy film's straight-through sample carries the light its
eval_null_transmission says, where Mitsuba 3.9's blendbsdf loses 40 % of it, and its scattered part is Mitsuba's."""
from __future__ import annotations

import math

import numpy as np
import pytest

SAMPLES = 200_000


@pytest.fixture(scope="module")
def jit(backend):
    if backend.variant.startswith("scalar"):
        pytest.skip("datagen's BSDF plugins are for the JIT variants (scalar ones keep Mitsuba's)")
    return backend


def _sampled(bsdf, incidence_deg: float):
    """(mean weight of straight-through samples, mean weight of rough (glossy) ones) over SAMPLES draws at one
    angle; the thin slab's mirror reflection is neither."""
    import drjit as dr
    import mitsuba as mi

    si = dr.zeros(mi.SurfaceInteraction3f, SAMPLES)
    theta = math.radians(incidence_deg)
    si.wi = mi.Vector3f(math.sin(theta), 0.0, math.cos(theta))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    si.n = mi.Vector3f(0, 0, 1)
    si.wavelengths = mi.Spectrum(450, 520, 590, 660)
    rng = np.random.default_rng(1)
    bs, weight = bsdf.sample(mi.BSDFContext(), si, mi.Float(rng.random(SAMPLES)),
                             mi.Point2f(rng.random(SAMPLES), rng.random(SAMPLES)))
    null = np.asarray(mi.has_flag(bs.sampled_type, mi.BSDFFlags.Null))
    glossy = np.asarray(mi.has_flag(bs.sampled_type, mi.BSDFFlags.Glossy))
    value = np.asarray(weight)[0]
    return float((value * null).mean()), float((value * glossy).mean()), si


@pytest.mark.parametrize("incidence_deg", [0.0, 18.0, 60.0])
def test_a_hazy_films_straight_through_sample_carries_its_null_transmission(jit, incidence_deg):
    import mitsuba as mi

    from datagen.render.bsdfs import plugin_name

    haze = 0.3
    thin = {"type": plugin_name("thindielectric"), "int_ior": 1.45,
            "specular_transmittance": {"type": "rgb", "value": [0.9, 0.9, 0.85]}}
    rough = {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.2, "int_ior": 1.45}
    ours = mi.load_dict({"type": plugin_name("blendbsdf"), "weight": haze, "bsdf_0": thin, "bsdf_1": rough})
    theirs = mi.load_dict({"type": "blendbsdf", "weight": haze, "bsdf_0": thin, "bsdf_1": rough})
    straight, scattered, si = _sampled(ours, incidence_deg)
    null_transmission = float(np.asarray(ours.eval_null_transmission(si))[0][0])
    # sampling and eval_null_transmission agree (measured within 0.2 %): light sampled through the film adds
    # what BSDF sampling through it would
    assert abs(straight / null_transmission - 1) < 0.01, (straight, null_transmission)
    # the rough lobe's samples are Mitsuba's own: the scattered light matches blendbsdf's, and haze x the rough
    # dielectric sampled alone
    their_straight, their_scattered, _ = _sampled(theirs, incidence_deg)
    _, rough_alone, _ = _sampled(mi.load_dict(rough), incidence_deg)
    assert abs(scattered / their_scattered - 1) < 0.01
    assert abs(scattered / (haze * rough_alone) - 1) < 0.02
    if incidence_deg == 18.0:
        # what the blend is for: Mitsuba 3.9's blendbsdf lets through 0.39 where the material says 0.65
        assert their_straight < 0.8 * null_transmission
