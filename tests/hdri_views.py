"""Pinhole photos cut from real HDR panoramas (equirectangular): real photographic content for `datagen overlay`
tests, tone-mapped to 8-bit sRGB like a camera's JPEG."""
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

from datagen.geometry.cameras import intrinsics


def pinhole_view(hdr: Path, width: int, height: int, fov_deg: float, yaw_deg: float = 0.0, pitch_deg: float = 0.0,
                 shift_m: float = 0.0, distance: float = 3.0) -> np.ndarray:
    """H x W x 3 uint8 sRGB of the panorama seen by a level pinhole camera turned by yaw (and pitch). `shift_m` moves
    the camera right by that much, as if the panorama were a sphere `distance` m away (a right stereo view)."""
    pano = cv2.imread(str(hdr), cv2.IMREAD_ANYDEPTH | cv2.IMREAD_COLOR)[..., ::-1].astype(np.float64)
    K = intrinsics(width, height, fov_deg)
    v, u = np.mgrid[0:height, 0:width].astype(np.float64)
    d = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    p = np.radians(pitch_deg)
    d = d @ np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]]).T
    if shift_m:                  # intersect the sphere of radius `distance` from the shifted centre
        o = np.array([shift_m, 0.0, 0.0])
        b = d @ o
        t = -b + np.sqrt(b * b - (o @ o - distance ** 2))
        d = o + t[..., None] * d
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
    lon = np.arctan2(d[..., 0], d[..., 2]) + np.radians(yaw_deg)
    lat = np.arcsin(np.clip(-d[..., 1], -1, 1))
    H, W = pano.shape[:2]
    x = ((lon / (2 * np.pi) + 0.5) % 1.0) * W
    y = (0.5 - lat / np.pi) * H
    rgb = cv2.remap(pano.astype(np.float32), x.astype(np.float32), y.astype(np.float32), cv2.INTER_LINEAR,
                    borderMode=cv2.BORDER_WRAP).astype(np.float64)
    rgb *= 0.18 / max(float(np.median(rgb.mean(-1))), 1e-6)          # auto exposure: median grey at 18 %
    rgb = np.clip(rgb, 0, 1)
    srgb = np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055)
    return np.round(srgb * 255).astype(np.uint8)


def save(pixels: np.ndarray, path: Path) -> Path:
    Image.fromarray(pixels).save(path)
    return path
