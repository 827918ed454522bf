"""A rendered scene as plain arrays plus its spec: what writers take (they never see renderer state)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from datagen.spec.models import CameraSpec, SceneSpec


@dataclass(frozen=True)
class ViewSample:
    camera: CameraSpec
    rgb: np.ndarray          # H x W x 3 float32 linear radiance
    gt: GroundTruth
    sensor: SensorDepth | None = None   # sensor-like depth, when the spec asks for it
    rgb_nobarrier: np.ndarray | None = None   # same camera and seed, ignored barriers (bands, film) removed
    rgb_nopackaging: np.ndarray | None = None # same camera and seed, all packaging removed, hard plastic too
    noisy: dict[str, np.ndarray] = field(default_factory=dict)  # denoised scenes with render.keep_noisy: the
                                                                # raw image of each of rgb / rgb_nobarrier / ...
    spp: np.ndarray | None = None    # H x W samples per pixel of rgb, when adaptively sampled
    transmittance: np.ndarray | None = None   # H x W x 3 float32 RGB transmittance through the barriers (overlays)


@dataclass(frozen=True)
class Sample:
    spec: SceneSpec
    views: tuple[ViewSample, ...]


@dataclass(frozen=True)
class GroundTruth:
    depth: np.ndarray      # H x W float32 planar z (m), 0 = no hit
    instance: np.ndarray   # H x W uint16
    semantic: np.ndarray   # H x W uint16
    material: np.ndarray   # H x W uint8
    normal: np.ndarray     # H x W x 3 float32, unit, OpenCV camera frame, facing the camera; 0 where no hit
    depth_back: np.ndarray | None = None   # H x W float32 z where the ray leaves the first-hit object
    depth_first: np.ndarray | None = None  # H x W float32 z of the first surface of any kind (scenes with barriers)
    barrier_mask: np.ndarray | None = None # H x W uint8 1 where depth_first hit an ignored barrier
    disparity: np.ndarray | None = None    # H x W float32 fx * baseline / depth (stereo views), 0 where no hit
    packaging: np.ndarray | None = None    # H x W uint8 packaging type of the first surface: 0 none, 1 soft, 2 hard




@dataclass(frozen=True)
class SensorDepth:
    depth: np.ndarray                 # H x W float32, 0 = hole
    ir_left: np.ndarray | None        # H x W uint8 (active stereo only)
    ir_right: np.ndarray | None


