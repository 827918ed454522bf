"""Adaptive sampling (`render.target_error`): `spp` samples in every pixel, more in the tiles whose estimated
error would stay above the target, up to `render.max_spp`.

A pilot pass of PILOT_SPP samples per pixel, in two independent halves A and B, estimates each 16 x 16 tile's
relMSE: the mean (A + B) / 2 of a pixel has variance (A - B)^2 / 4, over (mean^2 + 0.01) it is the relMSE the
benchmark reports; a tile's is the mean over its pixels and channels. RelMSE falls as 1 / samples, so a tile
gets the samples that bring its prediction to the target, rounded up to passes of `spp`, within [spp, max_spp].

The pilot's samples are not in the image. That keeps the image unbiased: how many samples a pixel gets depends
only on the pilot, and the image is the plain mean of samples drawn independently of it. (Averaging in the
samples that chose the count biases the image dark wherever light comes as rare bright paths, caustics and
fireflies: a tile whose pilot missed them looks converged and stops early. Measured on a glass caustic: 17 %
dark.) Every sample lands in its own pixel (a box filter, as the denoiser wants).

Passes go through datagen's render loop (render/loop.py), which renders a list of pixels: the list, the film
size and the seed are data, not code, so every pass of every scene reuses one compiled kernel (Mitsuba's own
render loop bakes the film's crop window into the kernel, so a tile would compile its own).
"""
from __future__ import annotations

from dataclasses import dataclass

import mitsuba as mi
import numpy as np

from datagen.render.loop import render_pixels
from datagen.render.wavelengths import WavelengthDensity

TILE = 16
PILOT_SPP = 4              # the pilot pass: two halves of 2 samples per pixel, for the error estimate only
RELMSE_EPSILON = 1e-2      # relMSE's offset: dark pixels count by absolute, not relative, error


@dataclass(frozen=True)
class AdaptiveImage:
    rgb: np.ndarray       # H x W x 3 float32 linear radiance
    spp: np.ndarray       # H x W uint32: samples spent per pixel


def tile_errors(half_a: np.ndarray, half_b: np.ndarray, tile: int = TILE) -> np.ndarray:
    """Estimated relMSE of the mean of two independent half images (H x W x 3 each), per tile (ceil(H / tile) x
    ceil(W / tile)); edge tiles average the pixels they have."""
    mean = (half_a + half_b) / 2
    per_pixel = ((half_a - half_b) ** 2 / 4 / (mean ** 2 + RELMSE_EPSILON)).mean(axis=-1)
    return _tile_means(per_pixel, tile)


def _tile_means(values: np.ndarray, tile: int) -> np.ndarray:
    height, width = values.shape
    rows, cols = -(-height // tile), -(-width // tile)
    padded = np.full((rows * tile, cols * tile), np.nan)
    padded[:height, :width] = values
    return np.nanmean(padded.reshape(rows, tile, cols, tile), axis=(1, 3))


def render_adaptive(scene, sensor, spp: int, target_error: float, max_spp: int, seed: int,
                    tile: int = TILE, wavelengths: WavelengthDensity | None = None) -> AdaptiveImage:
    """A film's image with `spp` samples in every pixel and up to `max_spp` in the tiles a pilot pass finds
    noisy: a tile gets the samples that bring its predicted relMSE (relMSE falls as 1 / samples) to
    `target_error`, in passes of `spp`."""
    if mi.variant().startswith("scalar"):
        raise RuntimeError(f"render.target_error: adaptive sampling needs a JIT variant (llvm or cuda), "
                           f"not {mi.variant()}")
    width, height = (int(v) for v in sensor.film().crop_size())
    everything = np.arange(height * width)
    half = PILOT_SPP // 2
    pilot = [render_pixels(scene, sensor, everything, half, _seed(seed, 0, h), wavelengths).reshape(height, width, 3)
             for h in (1, 2)]
    wanted = np.ceil(PILOT_SPP * tile_errors(*pilot, tile) / target_error / spp) * spp
    tile_spp = np.clip(wanted, spp, max(spp, max_spp // spp * spp)).astype(np.uint32)
    tile_of = (np.arange(height)[:, None] // tile * tile_spp.shape[1] + np.arange(width)[None, :] // tile).ravel()
    pixel_spp = tile_spp.ravel()[tile_of]
    sums = np.zeros((height * width, 3), dtype=np.float64)
    for k in range(int(tile_spp.max()) // spp):
        pixels = np.flatnonzero(pixel_spp > k * spp)
        sums[pixels] += render_pixels(scene, sensor, pixels, spp, _seed(seed, k + 1, 0), wavelengths) * spp
    rgb = (sums / pixel_spp[:, None]).reshape(height, width, 3).astype(np.float32)
    return AdaptiveImage(rgb, pixel_spp.reshape(height, width))


def _seed(seed: int, round_: int, stream: int) -> int:
    """Independent sample streams per pass (round 0: the pilot's two halves); pass 1 uses the spec's seed."""
    if round_ == 1 and stream == 0:
        return seed
    return (seed + (3 * round_ + stream) * 0x9E3779B1) & 0xFFFFFFFF
