"""Fit a view to a training repo's fixed image size: scale to cover WxH, centre-crop, and move K with it.

Pixel centres follow the same convention everywhere (pixel (0,0)'s centre at (0,0)): a source pixel centre u
lands at (u + 0.5) * s - 0.5 after scaling by s. Depth at a new pixel is interpolated bilinearly in 1/z between
the four source pixels around its ray when they lie on one smooth surface (within 2 %): 1/z is affine in image
coordinates on a plane, so this is exact on planes and close on curved surfaces. Elsewhere (edges, holes) it
takes the nearest source pixel, never a mix of two surfaces. At s = 1 (a pure crop) depth is copied exactly.
"""
from __future__ import annotations

import numpy as np
from PIL import Image

from datagen.geometry.cameras import sample_depth


def fit(rgb: np.ndarray, depth: np.ndarray, K: np.ndarray, size: tuple[int, int]):
    """(rgb, depth, K) of the view resized to cover `size` (W, H) and centre-cropped to it."""
    h0, w0 = depth.shape
    w, h = size
    s = max(w / w0, h / h0)
    nw, nh = max(w, round(w0 * s)), max(h, round(h0 * s))
    sx, sy = nw / w0, nh / h0           # equal up to rounding
    ox, oy = (nw - w) // 2, (nh - h) // 2
    image = Image.fromarray(rgb)
    if (nw, nh) != (w0, h0):
        image = image.resize((nw, nh), Image.LANCZOS)
    rgb_out = np.asarray(image)[oy:oy + h, ox:ox + w]
    depth_out = resample_depth(depth, (np.arange(w) + ox + 0.5) / sx - 0.5, (np.arange(h) + oy + 0.5) / sy - 0.5)
    K_out = np.array(K, dtype=np.float64)
    K_out[0, 0] *= sx
    K_out[1, 1] *= sy
    K_out[0, 2] = (K[0, 2] + 0.5) * sx - 0.5 - ox
    K_out[1, 2] = (K[1, 2] + 0.5) * sy - 0.5 - oy
    return np.ascontiguousarray(rgb_out), np.ascontiguousarray(depth_out), K_out


def resample_depth(depth: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Depth at source coordinates xs (columns) x ys (rows): bilinear in 1/z on smooth patches, else nearest."""
    h0, w0 = depth.shape
    x, y = np.meshgrid(xs, ys)
    nearest = depth[np.clip(np.round(y).astype(int), 0, h0 - 1), np.clip(np.round(x).astype(int), 0, w0 - 1)]
    z, smooth = sample_depth(depth, x, y)
    return np.where(smooth & (nearest > 0), z, nearest).astype(np.float32)
