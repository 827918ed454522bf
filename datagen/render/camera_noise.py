"""A camera's own noise on the clean (denoised) image: Poisson shot noise and Gaussian read noise in the sensor's
linear raw space, optional vignetting and an optional Bayer mosaic demosaiced by OpenCV. Ground truth is never
touched; the draws are per scene (spec.camera_noise) and seeded, so a scene re-renders to the same pixels.

Model, in the units the PNG is made from (x = exposure * linear radiance, s = the exposed value the sensor's full
well holds: 1 with the `clip` tone curve, up to the shoulder's `white` where the scene's highlights need it,
render/exposure.py sensor_white):
  electrons  e = x / s * full_well  (times the vignetting falloff), clipped at the full well
  raw        r = Poisson(e) + Normal(0, read_noise), in electrons (Poisson: normal approximation above 30 e-)
  image      y = r / full_well * s
so Var[y] = s x / full_well + (s read_noise / full_well)^2: the Poisson-Gaussian line a flat patch measures.
"""
from __future__ import annotations

import numpy as np

from datagen.spec.models import CameraNoiseSpec, CameraSpec

DIM = 30.0   # electrons: below, the exact Poisson quantile; above, its normal approximation


def vignetting(camera: CameraSpec, strength: float) -> np.ndarray:
    """H x W relative illumination: cos^4 of the angle off axis, blended with 1 by `strength` (0 = none)."""
    K = np.asarray(camera.K)
    u, v = np.meshgrid(np.arange(camera.width), np.arange(camera.height))
    tan2 = ((u - K[0, 2]) / K[0, 0]) ** 2 + ((v - K[1, 2]) / K[1, 1]) ** 2
    cos4 = 1.0 / (1.0 + tan2) ** 2
    return (1.0 - strength) + strength * cos4


def _bayer(image: np.ndarray) -> np.ndarray:
    """The RGGB mosaic of an H x W x 3 image: one channel per pixel."""
    mosaic = image[..., 1].copy()
    mosaic[0::2, 0::2] = image[0::2, 0::2, 0]
    mosaic[1::2, 1::2] = image[1::2, 1::2, 2]
    return mosaic


def _demosaic(mosaic: np.ndarray) -> np.ndarray:
    """OpenCV's bilinear demosaic of an RGGB mosaic in [0, 1] (16-bit, as a raw pipeline's)."""
    import cv2

    raw16 = np.round(np.clip(mosaic, 0.0, 1.0) * 65535).astype(np.uint16)
    # OpenCV names a pattern by its second row's first two pixels: RGGB is COLOR_BayerBG2RGB
    return cv2.cvtColor(raw16, cv2.COLOR_BayerBG2RGB).astype(np.float32) / 65535


def _shot(electrons: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Poisson(electrons) driven by one standard normal per pixel: its quantile below DIM electrons, the normal
    approximation above (exact to well under 1 % in variance there). One fixed draw per pixel, whatever the
    signal, keeps the noise of two images from one seed the same wherever they agree (numpy's poisson() draws a
    signal-dependent number of variates, so one differing pixel would shift the rest)."""
    from scipy.special import ndtr
    from scipy.stats import poisson

    shot = electrons + np.sqrt(electrons) * z
    dim = electrons < DIM
    shot[dim] = poisson.ppf(ndtr(z[dim]), electrons[dim])
    return shot


def apply(linear: np.ndarray, exposure: float, camera: CameraSpec, noise: CameraNoiseSpec, seed: int,
          saturation: float = 1.0) -> np.ndarray:
    """The linear image as this camera records it (same units as `linear`); the same seed gives the same noise,
    so a scene's paired images (with / without barriers) share it where they agree. `saturation`: the exposed
    value the sensor's full well holds (exposure.sensor_white)."""
    rng = np.random.default_rng(seed)
    scale = exposure / saturation
    x = np.clip(np.nan_to_num(linear, nan=0.0, posinf=0.0) * scale, 0.0, None).astype(np.float64)
    if noise.vignetting > 0:
        x = x * vignetting(camera, noise.vignetting)[..., None]
    signal = _bayer(x) if noise.bayer else x
    electrons = np.minimum(signal * noise.full_well, noise.full_well)
    shot = _shot(electrons, rng.standard_normal(electrons.shape))      # drawn first, then the read noise
    raw = shot + noise.read_noise * rng.standard_normal(electrons.shape)
    y = np.clip(raw / noise.full_well, 0.0, 1.0)
    if noise.bayer:
        y = _demosaic(y)
    return (y / scale).astype(np.float32)
