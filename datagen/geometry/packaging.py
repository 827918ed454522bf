"""Packaging geometry around one item, in the item's own (object) coordinates, as a pure function of the item's
mesh and the sampled parameters recorded in scene.json:

- soft wrap (poly bag, shrink wrap): the item's convex hull, for bags stretched to flat sealed ends and an
  optional header, subdivided, pushed out by an offset plus wrinkles and creases (|sin| ridges, never inwards).
  One closed two-sided film surface;
- hard shell (clamshell, blister): a rounded box around the item with a wall thickness, as two closed surfaces
  (outer, and inner facing inwards), so the plastic is a watertight solid; a blister adds a card backing.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import trimesh

from datagen.assets import Part
from datagen.assets.primitives import box_uv

SEAL_THICKNESS = 0.0015     # m: a sealed bag end is this thin
SHELL_SUBDIVISIONS = 4      # icosphere levels of the rounded box (2562 vertices per surface)


def _frame(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lo, hi, axis order longest -> thinnest) of the item's bounding box in object coordinates."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    return lo, hi, np.argsort(-(hi - lo))


def _seal_points(lo, hi, axes, params) -> np.ndarray:
    """Points of the flat seals beyond both ends of a bag's longest axis (and of its header), full width across
    the middle axis, SEAL_THICKNESS across the thinnest: the hull through them is a pillow-shaped bag."""
    u, v, w = axes
    centre = (lo + hi) / 2
    points = []
    ends = [(lo[u] - params["seal_length"], -1), (hi[u] + params["seal_length"], 1)]
    if params["header_length"] > 0:
        ends.append((hi[u] + params["seal_length"] + params["header_length"], 1))
    for s, _ in ends:
        for side in (-1, 1):
            for thin in (-1, 1):
                p = centre.copy()
                p[u] = s
                p[v] = centre[v] + side * ((hi[v] - lo[v]) / 2 + params["offset"])
                p[w] = centre[w] + thin * SEAL_THICKNESS / 2
                points.append(p)
    return np.array(points)


def _wrinkle_height(points: np.ndarray, wrinkles: list[list[float]]) -> np.ndarray:
    """Sum of |sin| ridges: each wrinkle is [dx, dy, dz, frequency (1/m), phase, amplitude (m)]. >= 0 everywhere,
    with sharp creases where a ridge's sine crosses zero."""
    h = np.zeros(len(points))
    for dx, dy, dz, freq, phase, amp in wrinkles:
        h += amp * np.abs(np.sin(2 * np.pi * freq * (points @ np.array([dx, dy, dz])) + phase))
    return h


@lru_cache(maxsize=64)
def _soft_wrap_cached(key: bytes, shape: tuple, params_items: tuple) -> trimesh.Trimesh:
    vertices = np.frombuffer(key, dtype=np.float64).reshape(shape)
    params = dict(params_items)
    params["wrinkles"] = [list(w) for w in params["wrinkles"]]
    lo, hi, axes = _frame(vertices)
    points = vertices if params["style"] == "shrink" else np.vstack([vertices, _seal_points(lo, hi, axes, params)])
    hull = trimesh.convex.convex_hull(points)
    v, f = trimesh.remesh.subdivide_to_size(hull.vertices, hull.faces, max_edge=params["edge"])
    mesh = trimesh.Trimesh(v, f, process=True)
    mesh.fix_normals()
    push = params["offset"] + _wrinkle_height(mesh.vertices, params["wrinkles"])
    moved = mesh.vertices + mesh.vertex_normals * push[:, None]
    return trimesh.Trimesh(moved, mesh.faces, process=False)


def soft_wrap_mesh(item_vertices: np.ndarray, params: dict) -> trimesh.Trimesh:
    """The film around an item (object coordinates): a closed surface `offset` + wrinkles outside its hull."""
    items = tuple(sorted((k, tuple(map(tuple, v)) if k == "wrinkles" else v) for k, v in params.items()))
    vertices = np.ascontiguousarray(item_vertices, dtype=np.float64)
    return _soft_wrap_cached(vertices.tobytes(), vertices.shape, items).copy()


def rounded_box(centre: np.ndarray, half: np.ndarray, radius: float) -> trimesh.Trimesh:
    """The Minkowski sum of a box and a sphere, exactly: each icosphere direction n maps to its support point
    (half - radius) * sign(n) + radius * n, so flat faces are planar and corners are spherical."""
    sphere = trimesh.creation.icosphere(subdivisions=SHELL_SUBDIVISIONS)
    n = np.asarray(sphere.vertices)
    return trimesh.Trimesh(centre + (half - radius) * np.sign(n) + radius * n, sphere.faces, process=False)


def hard_shell_meshes(item_vertices: np.ndarray, params: dict) -> tuple[trimesh.Trimesh, trimesh.Trimesh | None]:
    """(shell, card or None) around an item: the shell's outer surface is a rounded box `margin` outside the item's
    bounding box, its inner surface `wall` inside that, facing inwards; the corner radius is capped so the inner
    surface still clears the bounding box's corners. A blister's card lies `card_gap` under the thinnest side."""
    lo, hi, axes = _frame(item_vertices)
    centre, half = (lo + hi) / 2, (hi - lo) / 2 + params["margin"]
    wall = params["wall"]
    # the inner rounded box (half - wall, radius r - wall) contains the item's box iff margin >= wall + 0.423 (r - wall)
    radius = min(params["corner_radius"], wall + (params["margin"] - wall) / (1 - 1 / np.sqrt(3)), 0.9 * half.min())
    outer = rounded_box(centre, half, radius)
    inner = rounded_box(centre, half - wall, max(radius - wall, 1e-4))
    inner.invert()
    shell = trimesh.util.concatenate([outer, inner])
    if params["style"] != "blister":
        return shell, None
    u, v, w = axes
    size = np.empty(3)
    size[u], size[v], size[w] = 2 * half[u] + 2 * params["card_margin"], 2 * half[v] + 2 * params["card_margin"], params["card_thickness"]
    offset = np.zeros(3)
    offset[w] = -(half[w] + params["card_gap"] + params["card_thickness"] / 2)
    card = trimesh.creation.box(extents=size)
    card.apply_translation(centre + offset)
    return shell, card


def as_part(mesh: trimesh.Trimesh, name: str, smooth: bool = True) -> Part:
    """A Part with unit vertex normals (smooth across the film, split at the card's box edges)."""
    if not smooth:
        mesh = trimesh.graph.smooth_shade(mesh, angle=np.radians(30))
    normals = np.array(mesh.vertex_normals, dtype=np.float64)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    vertices = np.asarray(mesh.vertices, dtype=np.float64)

    return Part(name=name, vertices=vertices, faces=np.asarray(mesh.faces, dtype=np.int64),
                normals=normals.astype(np.float32), uv=box_uv(vertices, normals))


def package_mesh(kind: str, item_vertices: np.ndarray, params: dict) -> trimesh.Trimesh:
    """The packaging surface of one barrier kind in object coordinates (what renders and what collides)."""
    if kind == "soft_wrap":
        return soft_wrap_mesh(item_vertices, params)
    shell, card = hard_shell_meshes(item_vertices, params)
    if kind == "hard_shell":
        return shell
    if kind == "card":
        return card
    raise ValueError(f"unknown packaging kind {kind!r}")


def clearance(points: np.ndarray, item_vertices: np.ndarray) -> np.ndarray:
    """Lower bound of each point's distance outside the item's convex hull (negative inside it): the largest
    signed distance to the hull's face planes."""
    hull = trimesh.convex.convex_hull(item_vertices)
    normals = np.asarray(hull.face_normals)
    offsets = np.einsum("ij,ij->i", normals, np.asarray(hull.triangles)[:, 0])
    return (points @ normals.T - offsets).max(axis=1)
