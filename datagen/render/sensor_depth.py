"""Sensor-like depth: what a real active-stereo depth camera would report, holes and errors included.

Active stereo: the scene (same geometry and materials) is lit only by a random-dot projector between two
rectified cameras (the view and a copy `baseline` to its right) plus a dim ambient, rendered as two grey
"IR-like" images (the visible band stands in for near-IR), matched with OpenCV's semi-global matching, and
turned into depth z = fx * b / d. Glass refracts and films scatter the dots, so transparent objects give the
holes and wrong depths real sensors give. A noise model (depth-dependent Gaussian, dropout at depth edges and
at random) can follow, or be applied to the exact depth alone.
"""
from __future__ import annotations

import numpy as np

from datagen.assets import Catalog
from datagen.geometry.cameras import mitsuba_to_world
from datagen.materials.spectra import SRGB_LUMINANCE
from datagen.render.objects import to_objects
from datagen.render.scene_dict import build_scene_dict, sensor_dict
from datagen.spec.models import ActiveStereoSpec, CameraSpec, NoiseSpec, RenderSpec, SceneSpec, SensorSpec
from datagen.spec.sample import SensorDepth

EMITTER_KEYS = ("environment", "light")


def right_of(camera: CameraSpec, baseline: float) -> CameraSpec:
    """The same camera moved `baseline` along its own +x (a rectified pair: pure x translation)."""
    shift = np.eye(4)
    shift[0, 3] = -baseline
    w2c = shift @ np.asarray(camera.world_to_camera)
    return camera.model_copy(update={"name": f"{camera.name}_right", "world_to_camera": tuple(map(tuple, w2c))})


def dot_pattern(rng: np.random.Generator, size: int, density: float) -> np.ndarray:
    """A random-dot projector slide: isolated bright pixels on black, as in structured-light IR projectors."""
    dots = (rng.uniform(size=(size, size)) < density).astype(np.float32)
    return np.repeat(dots[..., None], 3, axis=2)


def ir_scene_dict(spec: SceneSpec, catalog: Catalog, camera: CameraSpec, cfg: ActiveStereoSpec, seed: int) -> dict:
    """The scene with its lights replaced by the projector and ambient, and the two IR cameras as sensors."""
    scene, _ = build_scene_dict(spec, catalog)
    scene = {k: v for k, v in scene.items()
             if not (k.startswith("sensor_") or k in EMITTER_KEYS or k.startswith("light_panel_"))}
    plain = RenderSpec(spp=cfg.spp, max_depth=spec.render.max_depth, exposure=1.0, seed=seed)
    right = right_of(camera, cfg.baseline)
    scene["sensor_0_left"] = sensor_dict(camera, plain)
    scene["sensor_1_right"] = sensor_dict(right, plain)
    projector = right_of(camera, cfg.baseline / 2)       # midway between the cameras, looking the same way
    pattern = dot_pattern(np.random.default_rng(seed), cfg.dot_resolution, cfg.dot_density)
    scene["projector"] = {"type": "projector", "fov": cfg.projector_fov_deg, "scale": cfg.projector_power,
                          "irradiance": {"type": "bitmap", "bitmap": pattern, "raw": False,
                                         "filter_type": "nearest"},
                          "to_world": [["matrix", mitsuba_to_world(np.asarray(projector.world_to_camera)).tolist()]]}
    if cfg.ambient > 0:
        scene["ambient"] = {"type": "constant", "radiance": {"type": "rgb", "value": [cfg.ambient] * 3}}
    return scene


def _grey8(linear: np.ndarray) -> np.ndarray:
    """Luminance with auto exposure (99.5th percentile -> 255), as an IR camera's 8-bit image."""
    y = linear[..., :3] @ SRGB_LUMINANCE
    top = max(float(np.percentile(y, 99.5)), 1e-6)
    return np.round(np.clip(y / top, 0, 1) ** (1 / 2.2) * 255).astype(np.uint8)


def match(left: np.ndarray, right: np.ndarray, cfg: ActiveStereoSpec, fx: float) -> np.ndarray:
    """Disparity (pixels, <= 0 where SGBM finds no match) of a rectified grey pair; the search range covers
    depths from cfg.min_depth out (a sensor's working range), rounded up to SGBM's multiple of 16."""
    import cv2

    b = cfg.block_size
    n_disp = 16 * max(1, int(np.ceil(fx * cfg.baseline / cfg.min_depth / 16)))
    sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=n_disp, blockSize=b,
                                 P1=8 * b * b, P2=32 * b * b, disp12MaxDiff=1, uniquenessRatio=10,
                                 speckleWindowSize=100, speckleRange=2, mode=cv2.STEREO_SGBM_MODE_SGBM_3WAY)
    return sgbm.compute(left, right).astype(np.float32) / 16.0


def active_stereo(spec: SceneSpec, catalog: Catalog, camera: CameraSpec, cfg: ActiveStereoSpec, seed: int):
    import mitsuba as mi

    scene = mi.load_dict(to_objects(ir_scene_dict(spec, catalog, camera, cfg, seed)), optimize=False)
    left = _grey8(np.array(mi.render(scene, sensor=0, spp=cfg.spp, seed=seed), dtype=np.float32))
    right = _grey8(np.array(mi.render(scene, sensor=1, spp=cfg.spp, seed=seed), dtype=np.float32))
    fx = float(np.asarray(camera.K)[0][0])
    disparity = match(left, right, cfg, fx)
    with np.errstate(divide="ignore"):
        depth = np.where(disparity > 0, fx * cfg.baseline / disparity, 0.0)
    return depth.astype(np.float32), left, right


def add_noise(depth: np.ndarray, cfg: NoiseSpec, rng: np.random.Generator) -> np.ndarray:
    """Depth-dependent Gaussian noise, dropout within edge_px of depth edges, and random dropout."""
    valid = depth > 0
    noisy = depth + rng.normal(size=depth.shape) * cfg.sigma_per_m2 * depth.astype(np.float64) ** 2
    edge = np.zeros_like(valid)
    if cfg.edge_px > 0:
        z = np.where(valid, depth, 0.0)
        jump = np.zeros_like(valid)
        across = np.abs(np.diff(z, axis=1)) > 0.02 * np.maximum(z[:, 1:], z[:, :-1])
        down = np.abs(np.diff(z, axis=0)) > 0.02 * np.maximum(z[1:, :], z[:-1, :])
        jump[:, 1:] |= across               # both pixels of a jump belong to the edge
        jump[:, :-1] |= across
        jump[1:, :] |= down
        jump[:-1, :] |= down
        for _ in range(cfg.edge_px):      # grow the edge band by one pixel per step
            grown = jump.copy()
            grown[1:] |= jump[:-1]
            grown[:-1] |= jump[1:]
            grown[:, 1:] |= jump[:, :-1]
            grown[:, :-1] |= jump[:, 1:]
            jump = grown
        edge = jump
    drop = (edge & (rng.uniform(size=depth.shape) < cfg.edge_dropout)) | (rng.uniform(size=depth.shape) < cfg.dropout)
    return np.where(valid & ~drop & (noisy > 0), noisy, 0.0).astype(np.float32)


def sensor_depth(spec: SceneSpec, catalog: Catalog, camera: CameraSpec, exact_depth: np.ndarray,
                 view_index: int) -> SensorDepth:
    sensor: SensorSpec = spec.sensor
    seed = (sensor.seed + 7919 * view_index) % (2**31 - 1)      # each view has its own pattern and noise
    depth, left, right = exact_depth, None, None
    if sensor.active_stereo is not None:
        depth, left, right = active_stereo(spec, catalog, camera, sensor.active_stereo, seed)
    if sensor.noise is not None:
        depth = add_noise(depth, sensor.noise, np.random.default_rng(seed))
    return SensorDepth(depth.astype(np.float32), left, right)
