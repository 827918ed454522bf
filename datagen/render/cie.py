"""The CIE 1931 colour matching functions on spectra.WAVELENGTHS, as Mitsuba itself evaluates them (so the RGB
fallback and the spectral render agree)."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from datagen.materials.spectra import WAVELENGTHS


@lru_cache(maxsize=None)
def _cie_table(variant: str) -> np.ndarray:
    """CIE 1931 x, y, z on WAVELENGTHS as Mitsuba evaluates them (needs an active variant)."""
    import mitsuba as mi

    return np.array([np.asarray(mi.cie1931_xyz(float(w))).ravel() for w in WAVELENGTHS], dtype=np.float64)


def cie_xyz() -> np.ndarray:
    import mitsuba as mi

    return _cie_table(mi.variant())


