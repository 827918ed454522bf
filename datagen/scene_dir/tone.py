"""The tone curve between exposed linear radiance and the PNG's display-linear values (before the sRGB encoding).

`clip`: display = clip(x, 0, 1), DESIGN.md's sRGB(clip(exposure * linear)).
`shoulder`: display = x up to `knee`, then a highlight shoulder that reaches 1 at `white` (and clips beyond), as
a camera's ISP or Blender's Filmic / AgX view transforms do: mid-tones stay exactly linear, highlights up to
`white` times the display's white keep their gradation instead of clipping. A dark pod with white labels spans
10-40x between its median and its highlights; with `clip` its median must sit near 0.03 to keep the labels from
clipping, with `shoulder` near 0.3.

The shoulder is Reinhard's extended operator on the part above the knee, u = (x - knee) / (1 - knee):
    g(u) = u (1 + u / b^2) / (1 + u),   b = (white - knee) / (1 - knee)
g(0) = 0 with slope 1 (the curve is C1 at the knee), g(b) = 1, and g is strictly increasing on [0, b], so the
curve is invertible below white (`inverse`), which metering and the camera-noise model use.
"""
from __future__ import annotations

import numpy as np

from datagen.spec.models import ToneSpec

CLIP = ToneSpec()


def display(x: np.ndarray, tone: ToneSpec = CLIP) -> np.ndarray:
    """Display-linear values in [0, 1] of exposed linear values `x` (any shape)."""
    x = np.clip(np.nan_to_num(x, nan=0.0, posinf=tone.white), 0.0, tone.white)
    if tone.curve == "clip":
        return np.minimum(x, 1.0)
    k, b = tone.knee, _b(tone)
    u = np.maximum(x - k, 0.0) / (1.0 - k)
    shoulder = k + (1.0 - k) * u * (1.0 + u / b**2) / (1.0 + u)
    return np.where(x <= k, x, np.minimum(shoulder, 1.0)).astype(np.asarray(x).dtype, copy=False)


def inverse(y: float, tone: ToneSpec = CLIP) -> float:
    """The exposed linear value that `display` maps to `y` (0 <= y <= 1)."""
    if tone.curve == "clip" or y <= tone.knee:
        return float(y)
    k, b = tone.knee, _b(tone)
    g = (y - k) / (1.0 - k)
    # u (1 + u/b^2) = g (1 + u)  ->  u^2 / b^2 + (1 - g) u - g = 0, the positive root
    a, c = 1.0 / b**2, 1.0 - g
    u = (-c + np.sqrt(c * c + 4.0 * a * g)) / (2.0 * a)
    return float(k + (1.0 - k) * u)


def saturation(tone: ToneSpec = CLIP) -> float:
    """The exposed value at which the image is white: where a camera's sensor saturates."""
    return 1.0 if tone.curve == "clip" else tone.white


def _b(tone: ToneSpec) -> float:
    return (tone.white - tone.knee) / (1.0 - tone.knee)
