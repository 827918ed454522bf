"""Cameras where the recipe puts them: one camera at a pose, or a rectified stereo pair around it."""
from __future__ import annotations

import numpy as np

from datagen.geometry.cameras import intrinsics, stereo_right
from datagen.recipe.models import CameraCfg
from datagen.spec.models import CameraSpec, matrix


def single_or_stereo(cfg: CameraCfg, rng: np.random.Generator, world_to_camera: np.ndarray) -> tuple[CameraSpec, ...]:
    """cam0 at a pose, or, with camera.stereo, the rectified pair left (at the pose) and right (+baseline along x)."""
    width, height = cfg.resolution
    K = matrix(intrinsics(width, height, cfg.fov_deg))
    if cfg.stereo is None:
        return (CameraSpec(name="cam0", width=width, height=height, fov_x_deg=cfg.fov_deg, K=K,
                           world_to_camera=matrix(world_to_camera)),)
    b = float(cfg.stereo.baseline.sample(rng))
    poses = {"left": world_to_camera, "right": stereo_right(world_to_camera, b)}
    return tuple(CameraSpec(name=name, width=width, height=height, fov_x_deg=cfg.fov_deg, K=K,
                            world_to_camera=matrix(w2c), baseline=b, stereo_pair=("left", "right"))
                 for name, w2c in poses.items())
