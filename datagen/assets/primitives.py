"""Analytic primitives (box, sphere, cylinder) as Parts, with sharp edges kept sharp."""
from __future__ import annotations

import numpy as np
import trimesh

from .errors import AssetError
from .parts import Part

CREASE_DEG = 30.0   # edges sharper than this get split normals (box edges, cylinder rims)


def primitive_part(primitive: str, size: tuple[float, float, float]) -> Part:
    """Triangle mesh of a primitive centred at its origin with full extents `size` (cylinder axis = z)."""
    if primitive == "box":
        mesh = trimesh.creation.box(extents=size)
    elif primitive == "cylinder":
        mesh = trimesh.creation.cylinder(radius=size[0] / 2, height=size[2], sections=64)
    elif primitive == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=4, radius=size[0] / 2)
    else:
        raise AssetError(f"unknown primitive {primitive!r}; expected one of box, sphere, cylinder")
    shaded = trimesh.graph.smooth_shade(mesh, angle=np.radians(CREASE_DEG))
    normals = np.array(shaded.vertex_normals, dtype=np.float64)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    vertices = np.asarray(shaded.vertices, dtype=np.float64)
    return Part(name=primitive, vertices=vertices, faces=np.asarray(shaded.faces, dtype=np.int64),
                normals=normals.astype(np.float32), uv=box_uv(vertices, normals))


def box_uv(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Box-projected texture coordinates: each vertex takes the two axes across its normal's dominant axis, in
    units of the largest extent, so procedural textures and bump maps land on primitives without stretching."""
    axis = np.argmax(np.abs(normals), axis=1)
    across = np.array([[1, 2], [0, 2], [0, 1]])[axis]
    extent = float(np.ptp(vertices, axis=0).max()) or 1.0
    rows = np.arange(len(vertices))[:, None]
    return ((vertices[rows, across] - vertices.min(axis=0)[across]) / extent).astype(np.float64)
