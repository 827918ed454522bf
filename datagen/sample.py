"""A rendered scene as plain arrays plus its spec: what writers take (they never see renderer state)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.groundtruth import GroundTruth
from datagen.sensor_depth import SensorDepth
from datagen.spec import CameraSpec, SceneSpec


@dataclass(frozen=True)
class ViewSample:
    camera: CameraSpec
    rgb: np.ndarray          # H x W x 3 float32 linear radiance
    gt: GroundTruth
    sensor: SensorDepth | None = None   # sensor-like depth, when the spec asks for it
    rgb_nobarrier: np.ndarray | None = None   # same camera and seed, ignored barriers (bands, film) removed
    rgb_nopackaging: np.ndarray | None = None # same camera and seed, all packaging removed, hard plastic too


@dataclass(frozen=True)
class Sample:
    spec: SceneSpec
    views: tuple[ViewSample, ...]
