"""Spectra of light sources and camera sensors, and their RGB stand-ins for RGB variants.

All spectra live on one wavelength grid (Mitsuba's visible range). An emitter's spectrum is scaled so its
luminance Y (CIE 1931, the same normalisation Mitsuba's film uses) equals the radiance the recipe asked for, so
colour temperature changes colour, not brightness. The CIE curves are passed in (`cie`): render/cie.py takes them
from Mitsuba itself (`mi.cie1931_xyz`), so the RGB fallback and the spectral render agree; this module is numpy only.
"""
from __future__ import annotations

import numpy as np

from datagen.recipe.resources import camera_responses, illuminants, spectrum_kinds

WAVELENGTHS = np.arange(360.0, 831.0, 5.0)      # nm, Mitsuba's MI_CIE_MIN .. MI_CIE_MAX
STEP = 5.0
# CIE XYZ -> linear sRGB (D65), the matrix Mitsuba's film uses
XYZ_TO_SRGB = np.array([[3.240479, -1.537150, -0.498535],
                        [-0.969256, 1.875991, 0.041556],
                        [0.055648, -0.204043, 1.057311]])
SRGB_LUMINANCE = np.array([0.2126, 0.7152, 0.0722])     # linear sRGB -> Y (Rec. 709 primaries)
def _gaussians(bands, wavelengths=WAVELENGTHS) -> np.ndarray:
    out = np.zeros_like(wavelengths)
    for centre, fwhm, peak in bands:
        sigma = fwhm / 2.3548
        out += peak * np.exp(-0.5 * ((wavelengths - centre) / sigma) ** 2)
    return out


def planck(temperature_k: float, wavelengths=WAVELENGTHS) -> np.ndarray:
    """Black-body spectral radiance (arbitrary units; only the shape is used)."""
    lam = wavelengths * 1e-9
    c2 = 1.4387769e-2   # m K
    return 1.0 / (lam ** 5 * np.expm1(c2 / (lam * temperature_k)))


def spd(kind: str, temperature_k: float | None = None) -> np.ndarray:
    """Relative spectral power of a named source on WAVELENGTHS (not yet normalised)."""
    if kind == "blackbody":
        if temperature_k is None:
            raise ValueError("a blackbody needs temperature_k")
        return planck(temperature_k)
    table = illuminants()
    if kind not in table:
        raise ValueError(f"unknown spectrum {kind!r}; known: {', '.join(spectrum_kinds())}")
    return _gaussians(table[kind])


def xyz(spectrum: np.ndarray, cie: np.ndarray) -> np.ndarray:
    """XYZ of a spectral radiance, with Y normalised like Mitsuba's film (a flat spectrum of 1 has Y = 1)."""
    table = cie
    return (spectrum[:, None] * table).sum(axis=0) / table[:, 1].sum()


def normalised(spectrum: np.ndarray, luminance: float, cie: np.ndarray) -> np.ndarray:
    """The spectrum scaled so its luminance Y is `luminance`."""
    return spectrum * (luminance / xyz(spectrum, cie)[1])


def linear_srgb(spectrum: np.ndarray, cie: np.ndarray) -> np.ndarray:
    return XYZ_TO_SRGB @ xyz(spectrum, cie)


def cct(spectrum: np.ndarray, cie: np.ndarray) -> float:
    """Correlated colour temperature (K), McCamy's approximation from CIE xy (good to ~2 K over 2000-12500 K)."""
    X, Y, Z = xyz(spectrum, cie)
    x, y = X / (X + Y + Z), Y / (X + Y + Z)
    n = (x - 0.3320) / (0.1858 - y)
    return float(449 * n ** 3 + 3525 * n ** 2 + 6823.3 * n + 5520.33)


def camera_bands(name: str) -> dict[str, np.ndarray]:
    """Per-channel sensitivity of a bundled camera (red, green, blue), each with unit integral."""
    table = camera_responses()
    if name not in table:
        raise ValueError(f"unknown camera response {name!r}; known: cie, {', '.join(sorted(table))}")
    cam = table[name]
    edge = cam.get("ir_cut_nm")
    cut = 1.0 if edge is None else 1.0 / (1.0 + np.exp((WAVELENGTHS - edge) / 6.0))
    bands = {}
    for channel in ("red", "green", "blue"):
        curve = _gaussians(cam[channel]) * cut
        bands[channel] = curve / (curve.sum() * STEP)
    return bands


def mitsuba_spectrum(values: np.ndarray) -> dict:
    """An irregular Mitsuba spectrum dict on WAVELENGTHS."""
    return {"type": "spectrum", "value": [(float(w), float(v)) for w, v in zip(WAVELENGTHS, values)]}
