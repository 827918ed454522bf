"""Shadow rays go to the lamps that light what the cameras see (render/light_selection.py): a lamp that lights
nothing in view keeps only the floor share, the weights move noise and not the image, and they cost no kernel."""
from __future__ import annotations

import numpy as np
import pytest

from datagen.render.light_selection import ENVIRONMENT_DIVISOR, FLOOR_SHARE
from helpers import box_hdrfilm, top_down_sensor

SIZE = 32
DIM_LAMPS = 5


@pytest.fixture(scope="module")
def jit(backend):
    if backend.variant.startswith("scalar"):
        pytest.skip("the weights are estimated in one vectorised launch (JIT variants)")
    from datagen.render.integrator import register

    register()
    return backend


def _lamp(centre, size: float, radiance: float) -> dict:
    import mitsuba as mi

    return {"type": "rectangle", "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [radiance] * 3}},
            "to_world": mi.ScalarTransform4f().translate(centre).rotate([1, 0, 0], 180).scale(size)}


def _scene():
    """A checkered floor seen from above, lit by one small bright lamp, DIM_LAMPS dim ones far off to the side,
    a lamp under the floor (it lights nothing the camera sees) and a dim sky."""
    import mitsuba as mi

    scene = {
        "type": "scene", "integrator": {"type": "datagen_path", "max_depth": 4},
        "sensor": top_down_sensor(box_hdrfilm(SIZE, SIZE), sampler="independent", fov=45),
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [0.05, 0.05, 0.05]}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale([3, 3, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard"}}},
        "bright": _lamp([0.5, 0.5, 2.0], 0.1, 400.0),
        "hidden": _lamp([0, 0, -1.0], 0.3, 400.0),
    }
    for k in range(DIM_LAMPS):
        scene[f"dim_{k}"] = _lamp([8.0 + k, -6.0, 3.0], 0.1, 100.0)
    return mi.load_dict(scene)


def _weights_by_name(scene) -> dict[str, float]:
    from datagen.render.light_selection import emitter_keys

    shares = np.array([e.sampling_weight() for e in scene.emitters()])
    return {key.split(".")[0]: w for key, w in zip(emitter_keys(scene), shares / shares.sum())}


def test_a_lamp_that_lights_nothing_in_view_keeps_only_the_floor_share(jit):
    from datagen.render.light_selection import select_visible_lights

    scene = _scene()
    assert select_visible_lights([scene], scene, scene.sensors(), seed=1) is not None
    shares = _weights_by_name(scene)                # what the scene now samples from
    assert abs(sum(shares.values()) - 1) < 1e-6
    floor = min(shares.values())
    assert shares["hidden"] == pytest.approx(floor, rel=1e-6)
    # the floor is FLOOR_SHARE of the uniform share, before the shares are renormalised
    uniform = 1 / len(shares)
    assert floor < FLOOR_SHARE * uniform * 1.001
    assert shares["bright"] > 0.5                        # one lamp lights most of what the camera sees
    # the sky's share is divided by ENVIRONMENT_DIVISOR: dim here, so it sits on the floor too
    assert shares["env"] == pytest.approx(floor, rel=1e-6)
    assert ENVIRONMENT_DIVISOR > 1


def test_the_weights_move_noise_not_the_image(jit):
    """Same scene, uniform and visible weights, 8 independent 32 spp renders each through datagen_path: image
    means equal within the renders' own spread (multiple importance sampling uses the same distribution), and the
    noise per pixel is lower with the weights."""
    import mitsuba as mi

    from datagen.render.light_selection import select_visible_lights

    uniform, weighted = _scene(), _scene()
    select_visible_lights([weighted], weighted, weighted.sensors(), seed=1)
    renders = {name: np.stack([np.array(mi.render(s, spp=32, seed=100 + k), dtype=np.float64)[..., :3]
                               for k in range(8)])
               for name, s in (("uniform", uniform), ("weighted", weighted))}
    means = {name: r.mean(axis=0) for name, r in renders.items()}
    for a, b in ((0, SIZE // 2), (SIZE // 2, SIZE)):           # top and bottom halves
        ratio = means["weighted"][a:b].mean() / means["uniform"][a:b].mean()
        assert abs(ratio - 1) < 0.02, ratio
    noise = {name: r.var(axis=0, ddof=1).mean() for name, r in renders.items()}
    assert noise["uniform"] > 2.0 * noise["weighted"], noise


def test_other_weights_compile_no_kernel(jit):
    """The estimate with other random points and a render with other weights reuse the kernels compiled before:
    the weights are data, not constants of the kernel."""
    import drjit as dr
    import mitsuba as mi

    from datagen.render.light_selection import select_visible_lights, set_weights

    scene = _scene()
    weights = select_visible_lights([scene], scene, scene.sensors(), seed=1)
    mi.render(scene, spp=2, seed=0)
    dr.set_flag(dr.JitFlag.KernelHistory, True)
    try:
        dr.kernel_history()
        select_visible_lights([scene], scene, scene.sensors(), seed=2)
        set_weights(scene, {key: w * (3.0 if k == 0 else 1.0) for k, (key, w) in enumerate(weights.items())})
        mi.render(scene, spp=2, seed=0)
        compiled = [k for k in dr.kernel_history() if k["type"] == dr.KernelType.JIT and not k["cache_hit"]]
    finally:
        dr.set_flag(dr.JitFlag.KernelHistory, False)
    assert all(k["operation_count"] < 100 for k in compiled), [k["operation_count"] for k in compiled]
