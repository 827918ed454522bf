"""Where the bands go in front of a photo: across the whole view, each at a drawn image row and tilt, a drawn gap
in front of the nearest surface the photo's depth shows under it (or at a drawn distance when there is no
depth). Sizes (width, thickness, sag, bow, twist) are drawn from the base recipe's shelf.bands, materials by
its band_material; the geometry is datagen's band (geometry/barriers.py), so these are ordinary BarrierSpecs.

The world frame is the shelf's: z up, the camera at (0, 0, camera_height) looking along +y, level (a photo's
roll is unknown and its horizon is taken as level), so the recipe's lights stand where they stand for a shelf."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.geometry.cameras import look_at
from datagen.layouts.bands import stretched
from datagen.overlay.config import PlaceCfg
from datagen.recipe.models import BandsCfg

PERCENTILE = 2.0        # the "nearest" surface under a band: a low percentile, robust to a few bad depth pixels
ITERATIONS = 3          # a band's footprint depends on its distance and the distance on the footprint
OVERSHOOT = 1.3         # anchors lie this far beyond the view's edges: no band end is seen


@dataclass(frozen=True)
class Placement:
    params: dict            # elastic_band params (world): start, end, width, thickness, sag, bow, twist_deg
    record: dict            # what was drawn and found: row, angle_deg, distance, front_gap, nearest


def camera_pose(height: float) -> np.ndarray:
    """world_to_camera (OpenCV) of the photo's camera in the overlay world frame."""
    eye = np.array([0.0, 0.0, height])
    return look_at(eye, eye + np.array([0.0, 1.0, 0.0]), up=(0.0, 0.0, 1.0))


def strip(shape: tuple[int, int], K: np.ndarray, row: float, angle: float, distance: float, half_width: float,
          sag: float) -> np.ndarray:
    """Pixels a band at this camera distance covers (bool H x W), its sag included: those within its half width
    of its centre line through (image centre, row) tilted by `angle`, and up to its sag below that line."""
    H, W = shape
    v, u = np.mgrid[0:H, 0:W]
    du, dv = u - (W - 1) / 2, v - row
    across = -np.sin(angle) * du + np.cos(angle) * dv     # signed pixels below the line (image y is down)
    half = half_width * K[1, 1] / distance
    return (across >= -half - 1) & (across <= half + sag * K[1, 1] / distance + 1)


def place_band(bands: BandsCfg, place: PlaceCfg, K: np.ndarray, shape: tuple[int, int], depth: np.ndarray | None,
               camera_height: float, rng: np.random.Generator) -> Placement:
    H, W = shape
    relaxed_w, relaxed_t = float(bands.relaxed_width.sample(rng)), float(bands.relaxed_thickness.sample(rng))
    stretch = float(bands.stretch.sample(rng))
    width, thickness = stretched(relaxed_w, relaxed_t, stretch)
    sag, bow, twist = float(bands.sag.sample(rng)), float(bands.bow.sample(rng)), float(bands.twist_deg.sample(rng))
    row = float(rng.uniform(0.1, 0.9)) * (H - 1)
    angle = float(np.radians(place.angle_deg.sample(rng)))
    gap = float(place.front_gap.sample(rng))
    distance = float(place.distance.sample(rng))         # drawn always: a photo's depth does not shift later draws
    nearest = None
    if depth is not None and (depth > 0).any():
        distance = float(np.median(depth[depth > 0]))
        for _ in range(ITERATIONS):
            under = depth[strip(shape, K, row, angle, distance, width / 2, sag) & (depth > 0)]
            if under.size == 0:
                break
            nearest = float(np.percentile(under, PERCENTILE))
            distance = max(nearest - gap, place.min_distance)
    distance = max(distance, place.min_distance)
    # the centre line in the camera frame (OpenCV), then in the world: camera (X, Y, Z) = world (X, Z - h, ...)
    centre = np.array([((W - 1) / 2 - K[0, 2]) / K[0, 0] * distance, (row - K[1, 2]) / K[1, 1] * distance, distance])
    reach = max(K[0, 2] + 0.5, W - K[0, 2] - 0.5) / K[0, 0] * distance
    half_length = OVERSHOOT * reach / max(abs(np.cos(angle)), 0.2)
    direction = np.array([np.cos(angle), np.sin(angle), 0.0])
    to_world = lambda p: [float(p[0]), float(p[2]), float(camera_height - p[1])]   # noqa: E731
    params = {"start": to_world(centre - half_length * direction), "end": to_world(centre + half_length * direction),
              "width": width, "thickness": thickness, "relaxed_width": relaxed_w, "relaxed_thickness": relaxed_t,
              "stretch": stretch, "sag": sag, "bow": bow, "twist_deg": twist}
    record = {"row": row, "angle_deg": float(np.degrees(angle)), "distance": distance, "front_gap": gap,
              "nearest": nearest}
    return Placement(params, record)
