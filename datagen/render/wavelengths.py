"""Wavelengths drawn from the scene's lamps (spectral importance sampling), for datagen's own render loop.

Mitsuba's hdrfilm draws a ray's four wavelengths from a fixed density that follows the sRGB curves, whatever
lights the scene. A fluorescent tube puts most of its power into lines a few nanometres wide, so a wavelength
that lands on a line carries tens of times the light of one beside it: colour noise everywhere, and red, green
or blue fireflies wherever a rare path reaches the lamp (measured on the default shelf scene: docs/rendering.md).

Here the four wavelengths come from a mixture: with weight LAMP_SHARE the lamps' emitted power times the CIE
curves (where the light is), otherwise the film's own density (which keeps every wavelength reachable, so the
estimate stays unbiased for light of any other colour, the environment's among it). Each sample is weighted by
1 / mixture density, the same estimator the film applies to its own density, so the image's expected value is
unchanged; only its noise moves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.materials import spectra
from datagen.render.cie import cie_xyz
from datagen.spec.models import EmissionSpec, LightsSpec

LAMP_SHARE = 0.5                       # of the mixture; the film's density keeps the rest
GRID = np.arange(360.0, 831.0, 1.0)    # nm, Mitsuba's visible range; 1 nm resolves the product of two 5 nm tables
WAVELENGTH_COUNT = 4                   # per ray, as Mitsuba's spectral variants carry them


@dataclass(frozen=True)
class WavelengthDensity:
    """A density over GRID (linear between the points, integrating to 1) the render loop draws wavelengths from."""
    values: np.ndarray          # len(GRID), float64
    lamp_share: float


def lamp_power(lights: LightsSpec) -> np.ndarray | None:
    """Emitted power per wavelength on GRID (arbitrary units) of the panels and the sphere light whose emission
    is a spectrum, each its radiance spectrum times its emitting area; None when no lamp has a spectrum
    (RGB emission, or lamps absent: the film's density is then as good as any)."""
    lamps: list[tuple[EmissionSpec, float]] = [(p.emission, p.size[0] * p.size[1]) for p in lights.panels]
    if lights.sphere is not None:
        lamps.append((lights.sphere.emission, 4 * np.pi * lights.sphere.radius ** 2))
    power = np.zeros_like(GRID)
    found = False
    for emission, area in lamps:
        if emission.spectrum == "rgb":
            continue
        values = spectra.normalised(spectra.spd(emission.spectrum, emission.temperature_k), emission.radiance,
                                    cie_xyz())
        power += area * np.interp(GRID, spectra.WAVELENGTHS, values)   # Mitsuba's irregular spectra: linear
        found = True
    return power if found and power.sum() > 0 else None


def lamp_density(lights: LightsSpec, film_density: np.ndarray) -> WavelengthDensity | None:
    """The mixture of the lamps' power times the CIE curves (x + y + z) and `film_density` (the film's own
    density on GRID), or None when the scene has no lamp with a spectrum."""
    power = lamp_power(lights)
    if power is None:
        return None
    cie = np.stack([np.interp(GRID, spectra.WAVELENGTHS, c) for c in cie_xyz().T], axis=-1)
    lamp = power * cie.sum(axis=-1)
    mixture = LAMP_SHARE * _normalised(lamp) + (1 - LAMP_SHARE) * _normalised(film_density)
    return WavelengthDensity(_normalised(mixture), LAMP_SHARE)


def _normalised(values: np.ndarray) -> np.ndarray:
    """`values` scaled to integrate to 1 over GRID (trapezoids: the density is linear between points)."""
    return values / float(((values[1:] + values[:-1]) / 2 * np.diff(GRID)).sum())


def film_density() -> np.ndarray:
    """The density hdrfilm draws wavelengths from in spectral variants (Mitsuba's pdf_rgb_spectrum), on GRID."""
    import mitsuba as mi

    return np.asarray(mi.pdf_rgb_spectrum(mi.Float(GRID)), dtype=np.float64)


def draw(density: WavelengthDensity, sample):
    """(wavelengths, their density), each a mi.Spectrum of WAVELENGTH_COUNT per ray, from one uniform `sample`
    per ray shifted by k / WAVELENGTH_COUNT (stratified, as Mitsuba draws its own). Traced by Dr.Jit: the
    density's table is data, so scenes with other lamps reuse the compiled kernel."""
    import drjit as dr
    import mitsuba as mi

    table = mi.ContinuousDistribution(mi.ScalarVector2f(float(GRID[0]), float(GRID[-1])), mi.Float(density.values))
    shifted = [sample + k / WAVELENGTH_COUNT for k in range(WAVELENGTH_COUNT)]
    drawn = [table.sample(dr.select(u >= 1, u - 1, u)) for u in shifted]
    return mi.Spectrum(*drawn), mi.Spectrum(*[table.eval_pdf_normalized(w) for w in drawn])
