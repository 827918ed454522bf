"""How a written image is exposed: the share of clipped pixels and the median luminance of the valid ones,
read from rgb.png (what a user sees) and depth.exr (valid = depth > 0). Behind the auto-exposure test and
tools/measure_exposure.py; the bounds the issue set are CLIPPED_MAX and MEDIAN_RANGE."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from datagen.materials.spectra import SRGB_LUMINANCE
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import from_srgb8, read_exr, read_png

CLIPPED_MAX = 0.01              # share of pixels at 255
MEDIAN_RANGE = (0.18, 0.55)     # median linear luminance of the valid pixels (0.18: mid grey)


@dataclass(frozen=True)
class Exposed:
    clipped: float      # share of all pixels with a channel at 255
    median: float       # median linear luminance (decoded sRGB, 1 = white) of the valid pixels

    @property
    def within(self) -> bool:
        return self.clipped < CLIPPED_MAX and MEDIAN_RANGE[0] <= self.median <= MEDIAN_RANGE[1]


def exposed(pixels: np.ndarray, valid: np.ndarray) -> Exposed:
    """The figures of 8-bit sRGB `pixels` (H x W x 3) over the mask `valid`."""
    rgb = pixels[..., :3]
    lum = from_srgb8(rgb) @ SRGB_LUMINANCE.astype(np.float32)
    return Exposed(clipped=float((rgb == 255).any(axis=-1).mean()),
                   median=float(np.median(lum[valid])) if valid.any() else 0.0)


def view_exposed(scene: Path, view: str, image: str = schema.RGB) -> Exposed:
    vdir = Path(scene) / view
    depth = read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL]
    return exposed(read_png(vdir / image), depth > 0)
