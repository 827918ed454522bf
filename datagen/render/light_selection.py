"""Which light a shadow ray goes to: each lamp in proportion to the light it casts on what the cameras see
(`render.light_selection: visible`), in place of Mitsuba's one-in-N.

Mitsuba picks the emitter of a shadow ray from a discrete distribution over the emitters' `sampling_weight`s,
1 each by default. A shelf scene has 15 ceiling panels and the environment; two panels over the camera's aisle
light most of the rack face and the row behind the shelf lights little of it, so most shadow rays went to lights
that add little. Here each emitter's weight is its share of the direct light (occluded by the scene's geometry)
at the first surfaces of camera rays through every view. An environment's share is divided by
ENVIRONMENT_DIVISOR: a smooth sky is found by BSDF sampling with any ray that leaves the scene, and the shadow
rays it drew were worth less where the lamps are small (measured in docs/rendering.md). Every emitter keeps at
least FLOOR_SHARE of the uniform share, so every light stays reachable.

Unbiased: Mitsuba's scene evaluates the same distribution in the multiple-importance weights of BSDF-sampled
emitter hits (Scene::pdf_emitter_direction); only where the shadow rays go changes. The weights are set on the
loaded scene (each emitter's `sampling_weight` is a scene parameter), computed once on the scene the depth ground
truth sees (the bands left out: the integrator's shadow rays cross them) and given unchanged to the paired
scenes, so a pair draws the same samples outside the bands. The distribution is data in the render kernel, so
scenes with other weights reuse the compiled kernel.
"""
from __future__ import annotations

import numpy as np

from datagen.render.objects import aligned

FLOOR_SHARE = 0.25          # the least an emitter gets, as a fraction of 1 / (number of emitters)
ENVIRONMENT_DIVISOR = 8.0   # an environment's share of the light is divided by this before normalising
POINTS_PER_VIEW = 4096      # camera rays per view
SAMPLES_PER_POINT = 4       # emitter samples per camera-ray hit and emitter


def visible_light_weights(scene, sensors, seed: int) -> np.ndarray | None:
    """Per emitter of `scene` (scene.emitters() order): its share of the direct light at the first hits of
    POINTS_PER_VIEW random camera rays of each sensor (the environment's divided by ENVIRONMENT_DIVISOR), floored
    at FLOOR_SHARE / count, summing to 1; None when there is one emitter or no light lands on what the cameras
    see. Needs a JIT variant (every hit, emitter and sample in one vectorised launch)."""
    import drjit as dr
    import mitsuba as mi

    emitters = scene.emitters()
    count = len(emitters)
    if count < 2:
        return None
    rng = np.random.default_rng(seed)

    def uniform(size: int):
        # aligned: Dr.Jit compiles its loads by the buffer's alignment (one kernel for every scene, not several)
        return mi.Float(aligned(rng.random(size, dtype=np.float32)))

    light = np.zeros(count)
    n = POINTS_PER_VIEW
    per_hit = count * SAMPLES_PER_POINT
    # every view samples the same layout: per_hit samples of each camera-ray hit, SAMPLES_PER_POINT per emitter
    hit = mi.UInt32(aligned(np.repeat(np.arange(n, dtype=np.uint32), per_hit)))
    which = np.tile(np.repeat(np.arange(count, dtype=np.uint32), SAMPLES_PER_POINT), n)
    emitter = dr.gather(mi.EmitterPtr, scene.emitters_dr(), mi.UInt32(aligned(which)))
    for sensor in sensors:
        film = mi.Point2f(uniform(n), uniform(n))
        # the ray's weight is the film's for its wavelengths: light counts as the film records it
        ray, ray_weight = sensor.sample_ray(0.0, uniform(n), film, mi.Point2f(0.5, 0.5))
        si = scene.ray_intersect(dr.gather(mi.Ray3f, ray, hit))
        facing = si.n * dr.sign(-dr.dot(si.n, dr.gather(mi.Vector3f, ray.d, hit)))
        sample = mi.Point2f(uniform(n * per_hit), uniform(n * per_hit))
        ds, weight = emitter.sample_direction(si, sample, si.is_valid())
        lit = si.is_valid() & (ds.pdf > 0) & ~scene.ray_test(si.spawn_ray_to(ds.p), si.is_valid())
        spectrum = mi.unpolarized_spectrum(weight) * dr.gather(mi.Spectrum, ray_weight, hit)
        mean = sum(spectrum[k] for k in range(len(spectrum))) / len(spectrum)    # over the ray's wavelengths
        value = dr.select(lit, dr.maximum(dr.dot(facing, ds.d), 0.0) * mean, 0.0)
        values = np.nan_to_num(np.array(value, dtype=np.float64), nan=0.0, posinf=0.0, neginf=0.0)
        light += np.bincount(which, weights=values, minlength=count)
    environment = np.array([e.is_environment() for e in emitters])
    light = np.where(environment, light / ENVIRONMENT_DIVISOR, light)
    if not light.sum() > 0:
        return None
    shares = np.maximum(light / light.sum(), FLOOR_SHARE / count)
    return shares / shares.sum()


def emitter_keys(scene) -> list[str]:
    """The scene parameter (mi.traverse key) of each emitter's sampling weight, in scene.emitters() order."""
    keys = []
    for emitter in scene.emitters():
        shape = emitter.get_shape()
        owner = f"{shape.id()}.emitter" if shape is not None else emitter.id()
        keys.append(f"{owner}.sampling_weight")
    return keys


def set_weights(scene, weights: dict[str, float]) -> None:
    """Give the emitters of `scene` these sampling weights (by emitter_keys); the scene rebuilds its emitter
    distribution. A key the scene lacks raises KeyError (the paired scenes hold the same lights)."""
    import mitsuba as mi

    params = mi.traverse(scene)
    for key, weight in weights.items():
        params[key] = float(weight)
    params.update()


def select_visible_lights(scenes: list, truth_scene, sensors, seed: int) -> dict[str, float] | None:
    """Weights from `truth_scene` through `sensors` (visible_light_weights) set on every scene of `scenes`;
    returns them by scene parameter, or None where they do not apply (the scenes stay uniform)."""
    weights = visible_light_weights(truth_scene, sensors, seed)
    if weights is None:
        return None
    by_key = dict(zip(emitter_keys(truth_scene), (float(w) for w in weights)))
    for scene in scenes:
        set_weights(scene, by_key)
    return by_key
