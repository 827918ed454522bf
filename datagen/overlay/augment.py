"""The paper's whole-image augmentations, when the recipe turns them on: brightness, per-channel gain and a box
blur, drawn once per photo and applied alike to rgb and rgb_nobarrier (linear RGB), so the pair still differs by
the bands alone. Off (the default), nothing is drawn and both images are left as they are."""
from __future__ import annotations

import numpy as np
from scipy.ndimage import uniform_filter

from datagen.overlay.config import AugmentCfg


def draw_augment(cfg: AugmentCfg, rng: np.random.Generator) -> dict:
    if not cfg.enabled:
        return {}
    return {"brightness": float(cfg.brightness.sample(rng)),
            "gain": [float(g) for g in np.atleast_1d(cfg.gain.sample(rng))],
            "box_blur_px": int(round(float(cfg.box_blur_px.sample(rng))))}


def augment(image: np.ndarray, draw: dict) -> np.ndarray:
    if not draw:
        return image
    out = image * np.float32(draw["brightness"]) * np.asarray(draw["gain"], dtype=np.float32)
    size = draw["box_blur_px"]
    if size > 1:
        out = uniform_filter(out, size=(size, size, 1), mode="nearest")
    return out.astype(np.float32)
