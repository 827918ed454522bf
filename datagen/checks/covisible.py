"""Pixels of one view that another view sees too: view i's surface points (from its depth and camera) projected
into view j, kept where j's depth there is the same surface. `verify`'s depth and id checks across views share it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.geometry.cameras import backproject, invert_rigid, sample_depth

SAME_SURFACE_REL = 0.02     # |z_j - z| / z below which view j's depth is taken for the same surface


@dataclass(frozen=True)
class Covisible:
    """View i's sampled valid pixels (rows v, columns u) and where they land in view j (x columns, y rows, z
    the point's depth in j, zj j's depth there); `same` marks those j sees as the same surface."""
    v: np.ndarray
    u: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    zj: np.ndarray
    same: np.ndarray


def covisible(di: dict, dj: dict, max_points: int = 40000) -> Covisible:
    """View i's pixels in view j where j sees the same surface: inside, j's depth smooth over the 2x2 pixels
    around the point and within SAME_SURFACE_REL of it, facing the same way (so two faces of a thin wall are
    never taken for one surface). `di`, `dj`: verify's view dicts (depth, normal, K, w2c)."""
    points, v, u = backproject(di["depth"], di["K"], di["w2c"], max_points)   # a fixed sample keeps big views fast
    cam = points @ dj["w2c"][:3, :3].T + dj["w2c"][:3, 3]
    K = dj["K"]
    z = cam[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = K[0, 0] * cam[:, 0] / z + K[0, 2], K[1, 1] * cam[:, 1] / z + K[1, 2]
    h, w = dj["depth"].shape
    inside = (z > 0) & (x >= 0) & (x < w - 1) & (y >= 0) & (y < h - 1)
    v, u, x, y, z = v[inside], u[inside], x[inside], y[inside], z[inside]
    zj, smooth = sample_depth(dj["depth"], x, y)
    same = smooth & (np.abs(zj - z) < SAME_SURFACE_REL * z)
    if di["normal"] is not None and dj["normal"] is not None:
        ni = di["normal"][v, u].astype(np.float64) @ invert_rigid(di["w2c"])[:3, :3].T
        nj = dj["normal"][np.round(y).astype(int), np.round(x).astype(int)].astype(np.float64)
        same &= (ni * (nj @ invert_rigid(dj["w2c"])[:3, :3].T)).sum(1) > 0.5
    return Covisible(v, u, x, y, z, zj, same)
