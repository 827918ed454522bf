"""More samples where the camera sees a band (`render.barrier_spp_factor`): `spp` in every pixel, `factor` x spp
in the pixels whose first surface is an ignored barrier (barrier_mask) and in a BORDER around them.

Why there: on the default shelf scene the bands cover about 5 % of the pixels and hold about 60 % of the
denoised image's error, and the light that reaches the camera through them comes in rare bright paths, which
the denoiser takes for noise and removes (36 spp: 7 % too dark behind the bands). Samples spent there buy more
than samples spent everywhere (docs/rendering.md, Samples behind the bands).

Unbiased: which pixels get the extra pass depends only on the scene's geometry (a ray cast per pixel centre,
groundtruth.py), never on the samples, and a pixel's value is the plain mean of all its samples. The border
keeps the denoiser's neighbourhood of a band's edge as clean as the band. The paired renders (without the
bands, without packaging) take the same pixels and counts, so outside the bands a pair's samples are the same
(spp alone would have saved them 26 % of their time for 8 % more error: tools/measure_paired_samples.py).
"""
from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from datagen.render.loop import render_film, render_pixels, samples_taken
from datagen.render.wavelengths import WavelengthDensity

BORDER = 8          # pixels around a band that get its samples: about the denoiser's reach at an edge


def barrier_pixels(barrier_mask: np.ndarray, border: int = BORDER) -> np.ndarray:
    """H x W bool: barrier_mask (nonzero: a band is the first surface) grown by `border` pixels (a square)."""
    grown = np.asarray(barrier_mask) > 0
    for axis in (0, 1):
        pad = [(border, border) if a == axis else (0, 0) for a in (0, 1)]
        grown = sliding_window_view(np.pad(grown, pad), 2 * border + 1, axis=axis).any(axis=-1)
    return grown


def render_with_barrier_samples(scene, sensor, spp: int, factor: int, pixels: np.ndarray, seed: int,
                                wavelengths: WavelengthDensity | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(H x W x 3 float32 linear radiance, H x W uint32 samples per pixel): the film at `spp`, and factor - 1
    more sets of `spp` in the `pixels` (H x W bool), each pixel the mean of all its samples.

    The extra sets go in one launch, the pixel list repeated factor - 1 times (a launch of a few pixels costs
    0.16 CPU-s here, so passes would cost about the same), and sets of `spp` keep the sampler's count as the
    recipe chose it (multijitter rounds other counts up, 48 -> 49)."""
    image = render_film(scene, sensor, spp, seed, wavelengths).astype(np.float64)
    height, width = image.shape[:2]
    taken = samples_taken(sensor, spp)
    counts = np.full((height, width), taken, dtype=np.uint32)
    chosen = np.flatnonzero(pixels.ravel())
    if factor > 1 and chosen.size:
        extra = render_pixels(scene, sensor, np.tile(chosen, factor - 1), spp, extra_seed(seed), wavelengths)
        sums = image.reshape(-1, 3)[chosen] + extra.reshape(factor - 1, chosen.size, 3).sum(axis=0)
        image.reshape(-1, 3)[chosen] = sums / factor
        counts.ravel()[chosen] = factor * taken
    return image.astype(np.float32), counts


def extra_seed(seed: int) -> int:
    """The extra sets' sample stream: independent of the first pass's (`seed`)."""
    return int(np.random.SeedSequence([seed, 0xBA22]).generate_state(1)[0])
