"""datagen_path converges to the same image as stock `path` (paired Student t tests per region and channel at a
family-wise false-positive rate fixed in advance: tests/integrator_equality.py), the test has the power to see a
3 % change of light, truncation and Russian roulette are `path`'s at equal max_depth, and behind a thin sheet
datagen_path is far less noisy."""
import numpy as np
import pytest

import integrator_equality as eq

MAX_DETECTABLE_BIAS = 0.03     # every region of every case must detect a 3 % bias 9 times in 10


@pytest.mark.parametrize("case", list(eq.CASES))
def test_datagen_path_converges_to_stock_path(backend, case):
    result = eq.compare(case, seed=100 + list(eq.CASES).index(case))
    assert not result.failures(), result.failures()
    # ... and not because the case is too noisy to see a bias
    assert result.detectable_bias().max() <= MAX_DETECTABLE_BIAS, np.round(result.detectable_bias(), 3)


def test_the_equality_test_rejects_3_percent_more_light(backend):
    """Power check: datagen_path with every emitter 3 % brighter fails in every region and channel."""
    result = eq.compare("one_sheet", seed=100, light_scale=1.03)
    assert len(result.failures()) == eq.TESTS_PER_CASE, result.failures()


@pytest.mark.parametrize("max_depth", [2, 3, 6])
def test_without_sheets_datagen_path_is_path_sample_for_sample(backend, max_depth):
    """Same seed, same random numbers: truncation and Russian roulette (from the first bounce, past a glass ball
    whose throughput reaches the 0.95 survival cap) take the same decisions on every path."""
    case = eq.Case("no_sheet", max_depth=max_depth, rr_depth=1, spp=16)
    stock, ours = (eq.render("no_sheet", name, 5, case, size=16) for name in ("path", "datagen_path"))
    assert np.abs(ours - stock).max() <= 1e-5 * stock.max()


@pytest.mark.parametrize("scene,max_depth", [("one_sheet", 2), ("one_sheet", 3), ("two_sheets", 4)])
def test_a_null_crossing_counts_one_depth_as_in_path(backend, scene, max_depth):
    """At these depths `path` cannot reach the light from the floor through the sheets (a crossing is a
    vertex), so light sampling through them must not either: same seed, same image."""
    case = eq.Case(scene, max_depth=max_depth, rr_depth=1, spp=16)
    stock, ours = (eq.render(scene, name, 6, case, size=16) for name in ("path", "datagen_path"))
    assert np.abs(ours - stock).max() <= 1e-5 * stock.max()
    # the floor (depth k + 1 under k sheets) sees the light through them from max_depth 2k + 2 on: the limit
    # above is what kept it dark
    lit = 4 if scene == "one_sheet" else 6
    deeper = eq.render(scene, "datagen_path", 6, eq.Case(scene, max_depth=lit, rr_depth=1, spp=16), size=16)
    assert deeper.mean() > 1.2 * ours.mean()


def test_light_behind_the_sheet_is_far_less_noisy(backend):
    # a small, bright bulb: the hard case for `path`
    stacks = {name: np.array([eq.render("one_sheet", name, k, spp=16, size=24, light_half=0.04) for k in range(6)])
              for name in ("path", "datagen_path")}
    # the floor and box seen through the sheet: not the few pixels showing the bulb's reflection in it
    seen = stacks["datagen_path"].mean(axis=(0, -1))
    floor = seen < 3 * np.median(seen)
    variance = {name: images.var(axis=0, ddof=1).mean(axis=-1)[floor].mean() for name, images in stacks.items()}
    assert variance["datagen_path"] * 5 < variance["path"], variance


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


def test_critical_value_is_students_t_not_the_normal():
    """Bonferroni over the family, two-sided, n - 1 = 255 degrees of freedom (scipy's t quantile)."""
    from scipy import stats

    crit = eq.critical_t(255)
    assert stats.t.sf(crit, 255) * 2 * eq.FAMILY == pytest.approx(eq.ALPHA)
    assert crit > stats.norm.isf(eq.ALPHA / (2 * eq.FAMILY))
