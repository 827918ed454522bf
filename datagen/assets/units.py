"""Units and axes of a source file: detect millimetres/centimetres from extents, turn Y-up into Z-up."""
from __future__ import annotations

import logging

import numpy as np

log = logging.getLogger("datagen.assets")

UNIT_SCALE = {"m": 1.0, "cm": 0.01, "mm": 0.001}
# warehouse items are a few centimetres to about a metre; the first unit that lands the largest extent here wins.
# Millimetres come before centimetres because scan sets (BOP, KIT, YCB raw) are far more often in mm.
PLAUSIBLE_EXTENT_M = (0.03, 2.5)
DETECTION_ORDER = ("m", "mm", "cm")

Y_UP_TO_Z_UP = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])   # +90 deg about x: file +y becomes +z


def detect_units(max_extent: float, source: str) -> str:
    lo, hi = PLAUSIBLE_EXTENT_M
    for unit in DETECTION_ORDER:
        if lo <= max_extent * UNIT_SCALE[unit] <= hi:
            if unit != "m":
                log.info("%s: largest extent %.4g file units -> assuming %s (%.3f m); override with --units",
                         source, max_extent, unit, max_extent * UNIT_SCALE[unit])
            return unit
    unit = "m" if max_extent < lo else "mm"
    log.warning("%s: largest extent %.4g file units fits no unit's plausible size %s m; assuming %s; "
                "override with --units", source, max_extent, PLAUSIBLE_EXTENT_M, unit)
    return unit


def up_rotation(up: str) -> np.ndarray:
    if up == "z":
        return np.eye(3)
    if up == "y":
        return Y_UP_TO_Z_UP
    raise ValueError(f"up axis must be 'z' or 'y', got {up!r}")
