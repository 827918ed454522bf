"""Part: one renderable piece of an asset (one material, one texture), as plain arrays."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Part:
    """Triangles of one material in asset coordinates (metres, z up).

    uv follow the OBJ convention (origin at the image's bottom-left, v up). Colours are sRGB in [0, 1].
    """

    name: str
    vertices: np.ndarray                       # (N, 3) float64
    faces: np.ndarray                          # (M, 3) integer vertex indices
    normals: np.ndarray | None = None          # (N, 3) unit vertex normals, or None to compute
    uv: np.ndarray | None = None               # (N, 2) texture coordinates
    colors: np.ndarray | None = None           # (N, 3) per-vertex sRGB colours
    texture: np.ndarray | None = None          # (H, W, 3) uint8 sRGB image, used with uv
    base_color: tuple[float, float, float] = (0.7, 0.7, 0.7)   # sRGB, where there is no texture or colours
    opacity: float = 1.0                       # MTL `d` (1 - `Tr`); < 1 hints at a transparent material
    material_class: int | None = None          # fixed class of this part (a blister's clear bubble: 5); None = the object's
    flags: tuple[str, ...] = field(default=())  # what import had to fix or give up on, for the catalog entry

    @property
    def triangles(self) -> int:
        return int(len(self.faces))
