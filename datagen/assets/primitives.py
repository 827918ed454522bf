"""Analytic primitives (box, sphere, cylinder) as Parts, with sharp edges kept sharp."""
from __future__ import annotations

import functools

import numpy as np
import trimesh

from datagen.assets.errors import AssetError
from datagen.assets.parts import Part

CREASE_DEG = 30.0   # edges sharper than this get split normals (box edges, cylinder rims)
BOX_UV_METRES = 0.25  # m of surface per unit of metric uv (static scenery: shelf bins, frames, shelf models)


def primitive_part(primitive: str, size: tuple[float, float, float]) -> Part:
    """Triangle mesh of a primitive centred at its origin with full extents `size` (cylinder axis = z)."""
    unit_vertices, faces, unit_normals = _unit_mesh(primitive)
    scale = np.asarray(size, dtype=np.float64)
    vertices = unit_vertices * scale
    normals = unit_normals / scale            # normals of a stretched surface: the inverse stretch, renormalised
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return Part(name=primitive, vertices=vertices, faces=faces.copy(), normals=normals.astype(np.float32),
                uv=box_uv(vertices, normals))


@functools.lru_cache(maxsize=None)
def _unit_mesh(primitive: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices, faces, normals) at unit extents, shaded once per process: stretching keeps which edges are
    creases (box edges and cylinder rims stay 90 degrees), so every size reuses it (shading cost 5 ms a call)."""
    if primitive == "box":
        mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    elif primitive == "cylinder":
        mesh = trimesh.creation.cylinder(radius=0.5, height=1.0, sections=64)
    elif primitive == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=4, radius=0.5)
    else:
        raise AssetError(f"unknown primitive {primitive!r}; expected one of box, sphere, cylinder")
    shaded = trimesh.graph.smooth_shade(mesh, angle=np.radians(CREASE_DEG))
    normals = np.array(shaded.vertex_normals, dtype=np.float64)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    arrays = (np.asarray(shaded.vertices, dtype=np.float64), np.asarray(shaded.faces, dtype=np.int64), normals)
    for a in arrays:
        a.flags.writeable = False
    return arrays


def box_uv(vertices: np.ndarray, normals: np.ndarray, unit: float | None = None) -> np.ndarray:
    """Box-projected texture coordinates: each vertex takes the two axes across its normal's dominant axis, in
    units of the largest extent (or of `unit` metres: metric uv, one texel size whatever the object's size), so
    procedural textures and bump maps land on primitives without stretching."""
    axis = np.argmax(np.abs(normals), axis=1)
    across = np.array([[1, 2], [0, 2], [0, 1]])[axis]
    extent = unit or float(np.ptp(vertices, axis=0).max()) or 1.0
    rows = np.arange(len(vertices))[:, None]
    return ((vertices[rows, across] - vertices.min(axis=0)[across]) / extent).astype(np.float64)
