"""out = T * photo_blurred + L inside the bands, the photo itself outside them (exactly: its own pixels).

photo_blurred = (1 - h) * photo + h * G_sigma(photo): a band's hazy (rough) lobe carries the share h of the light it
transmits (render/sheets.py `haze_lobe`) and spreads its direction by an angle sigma_theta; what lies at camera
depth z_behind, seen through a band at z_band, is then spread over sigma = fx * tan(sigma_theta) * (z_behind -
z_band) / z_behind pixels. The per-pixel Gaussian is interpolated between a few fixed blur levels."""
from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter

BLUR_LEVELS = (0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0)     # pixels; wider spreads are clipped to the last


def blur_sigma(fx: float, sigma_rad: np.ndarray, band_z: np.ndarray, behind_z: np.ndarray) -> np.ndarray:
    """Per-pixel Gaussian sigma (pixels) of what a band's hazy lobe shows of the surface behind it."""
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = fx * np.tan(sigma_rad) * np.maximum(behind_z - band_z, 0.0) / behind_z
    return np.where((band_z > 0) & (behind_z > 0), spread, 0.0).astype(np.float32)


def variable_blur(image: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Each pixel blurred by its own Gaussian sigma (H x W), linearly between the two nearest BLUR_LEVELS."""
    sigma = np.clip(sigma, 0.0, BLUR_LEVELS[-1])
    out = image.copy()
    needed = [s for k, s in enumerate(BLUR_LEVELS) if k == 0 or BLUR_LEVELS[k - 1] < sigma.max()]
    levels = [image if s == 0 else gaussian_filter(image, sigma=(s, s, 0), mode="nearest") for s in needed]
    for k in range(1, len(levels)):
        lo, hi = BLUR_LEVELS[k - 1], BLUR_LEVELS[k]
        sel = (sigma > lo) & (sigma <= hi)
        t = ((sigma[sel] - lo) / (hi - lo))[:, None]
        out[sel] = (1 - t) * levels[k - 1][sel] + t * levels[k][sel]
    return out


def composite(photo: np.ndarray, transmittance: np.ndarray, light: np.ndarray, mask: np.ndarray, share: np.ndarray,
              sigma: np.ndarray) -> np.ndarray:
    """Linear RGB out = T * ((1 - h) photo + h G_sigma(photo)) + L where mask, photo elsewhere (all H x W [x 3])."""
    blurred = variable_blur(photo, np.where(mask, sigma, 0.0))
    behind = (1 - share[..., None]) * photo + share[..., None] * blurred
    return np.where(mask[..., None], transmittance * behind + light, photo).astype(np.float32)
