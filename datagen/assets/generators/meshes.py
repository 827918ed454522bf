"""Mesh pieces of the procedural items: UV charts, shared normals along smoothing groups, surfaces of revolution (a
lathe with UVs), and parts assembled from pieces."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from datagen.assets.parts import Part


@dataclass(frozen=True)
class _Piece:
    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    group: int = 0                      # smoothing group, used when normals is None
    normals: np.ndarray | None = None   # exact normals, when the shape knows them


def _compact(vertices: np.ndarray, faces: np.ndarray, *per_vertex: np.ndarray):
    """Drop vertices no face uses (the spare copies at a ring's poles)."""
    used = np.zeros(len(vertices), bool)
    used[faces.ravel()] = True
    remap = np.cumsum(used) - 1
    return (vertices[used], remap[faces]) + tuple(a[used] for a in per_vertex)


def _weld_keys(vertices: np.ndarray) -> np.ndarray:
    """Index of each vertex's position class (positions equal to 1e-9 m), for sharing normals across UV seams."""
    _, inverse = np.unique(np.round(vertices * 1e9).astype(np.int64), axis=0, return_inverse=True)
    return inverse.ravel()


def _smooth_normals(vertices: np.ndarray, faces: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals, averaged over every face of the same smoothing group at the same position."""
    tri = vertices[faces]
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])      # length = 2 * area: the weight
    keys = _weld_keys(vertices)
    # one accumulator per (position, group), so a sharp edge (two groups) keeps two normals
    _, slot = np.unique(np.stack([keys, groups]), axis=1, return_inverse=True)
    slot = slot.ravel()
    acc = np.zeros((slot.max() + 1, 3))
    for corner in range(3):
        np.add.at(acc, slot[faces[:, corner]], face_n)
    n = acc[slot]
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _assemble(pieces: list[_Piece]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Concatenate pieces into one (vertices, faces, uv, normals) set."""
    offsets = np.cumsum([0] + [len(p.vertices) for p in pieces])
    v = np.concatenate([p.vertices for p in pieces])
    f = np.concatenate([p.faces + o for p, o in zip(pieces, offsets)])
    uv = np.concatenate([p.uv for p in pieces])
    groups = np.concatenate([np.full(len(p.vertices), p.group) for p in pieces])
    n = _smooth_normals(v, f, groups)
    for p, o in zip(pieces, offsets):
        if p.normals is not None:
            n[o:o + len(p.vertices)] = p.normals
    return v, f.astype(np.int32), np.clip(uv, 0.0, 1.0), n


def _ring_piece(rings: np.ndarray, uv: np.ndarray, group: int = 0) -> _Piece:
    """Quads between consecutive closed rings (K, n+1, 3), whose last column repeats the first (the UV seam).

    Rings must run counter-clockwise seen from the side the stack advances to, so the quads face outward. A ring
    shrunk to a point (a pole) turns its quads into a triangle fan instead of zero-area slivers.
    """
    k, m = rings.shape[:2]
    idx = np.arange(k * m).reshape(k, m)
    pole = np.ptp(rings, axis=1).max(axis=1) < 1e-12
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
    lower = np.stack([a, b, c], axis=-1)[~pole[:-1]].reshape(-1, 3)
    upper = np.stack([a, c, d], axis=-1)[~pole[1:]].reshape(-1, 3)
    faces = np.concatenate([lower, upper])
    v, f, t = _compact(rings.reshape(-1, 3), faces, uv.reshape(-1, 2))
    return _Piece(v, f, t, group)


def _angles(segments: int) -> tuple[np.ndarray, np.ndarray]:
    """cos/sin of segments+1 angles around a ring; exact at the seam and quarter turns, so extents are exact."""
    t = np.linspace(0.0, 2 * np.pi, segments + 1)
    c, s = np.cos(t), np.sin(t)
    quarter = t / (np.pi / 2)
    exact = np.abs(quarter - np.round(quarter)) < 1e-9
    q = np.round(quarter[exact]).astype(int) % 4
    c[exact] = np.array([1.0, 0.0, -1.0, 0.0])[q]
    s[exact] = np.array([0.0, 1.0, 0.0, -1.0])[q]
    return c, s


def _chain(*segments: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """Join profile segments that share end points; returns the points and each segment's first index."""
    points, starts = [np.asarray(segments[0], float)], [0]
    for seg in segments[1:]:
        seg = np.asarray(seg, float)
        if not np.allclose(points[-1][-1], seg[0]):
            raise AssertionError("profile segments must share their end points")
        starts.append(sum(len(p) for p in points) - 1)
        points.append(seg[1:])
    return np.concatenate(points), starts


def _arc(center: tuple[float, float], radius: float, start_deg: float, end_deg: float, steps: int) -> np.ndarray:
    t = np.radians(np.linspace(start_deg, end_deg, steps + 1))
    return np.stack([center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)], axis=1)


def _lathe_rings(profile: np.ndarray, segments: int) -> np.ndarray:
    """Revolve an (r, z) profile, listed bottom to top, about the z axis: rings (K, segments+1, 3)."""
    c, s = _angles(segments)
    r, z = profile[:, :1], profile[:, 1:]
    return np.stack([r * c, r * s, np.broadcast_to(z, (len(profile), segments + 1))], axis=-1)


def _around_uv(profile: np.ndarray, rect: tuple[float, float, float, float], segments: int) -> np.ndarray:
    """u around (increasing counter-clockwise, i.e. left to right seen from outside), v by arc length upward."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(profile, axis=0), axis=1))])
    u0, v0, u1, v1 = rect
    u = u0 + (u1 - u0) * np.linspace(0.0, 1.0, segments + 1)
    v = v0 + (v1 - v0) * arc / arc[-1]
    return np.stack(np.broadcast_arrays(u[None, :], v[:, None]), axis=-1)


def _disc_uv(profile: np.ndarray, rect: tuple[float, float, float, float], segments: int,
             from_below: bool) -> np.ndarray:
    """Planar projection of a lid onto a disc inscribed in rect; mirrored for a bottom lid so print reads right."""
    c, s = _angles(segments)
    rho = profile[:, :1] / profile[:, 0].max()
    u0, v0, u1, v1 = rect
    sign = -1.0 if from_below else 1.0
    u = (u0 + u1) / 2 + sign * (u1 - u0) / 2 * rho * c
    v = (v0 + v1) / 2 + (v1 - v0) / 2 * rho * s
    return np.stack([u, v], axis=-1)


@dataclass(frozen=True)
class _LatheLayout:
    """Atlas for a lathed part: the unrolled side on top, bottom and top lids side by side below it."""

    side: tuple[float, float, float, float]
    bottom: tuple[float, float, float, float]
    top: tuple[float, float, float, float]
    side_size: tuple[float, float]       # metres covered by the side rect
    lid_size: tuple[float, float]


def _lathe_layout(radius: float, side_length: float, lid_radius: float) -> _LatheLayout:
    # one scale for all charts, so print has the same density on the side and the lids
    w_side, d = 2 * np.pi * radius, 2 * lid_radius
    width, height = max(w_side, 2 * d), side_length + d
    k = 0.98 / max(width, height)
    m = 0.01
    return _LatheLayout(side=(m, m + k * d, m + k * w_side, m + k * height),
                        bottom=(m, m, m + k * d, m + k * d),
                        top=(m + k * d, m, m + 2 * k * d, m + k * d),
                        side_size=(w_side, side_length), lid_size=(d, d))


def _lathe_part_pieces(profile: np.ndarray, bottom_end: int, top_start: int, layout: _LatheLayout,
                       segments: int, sharp: tuple[int, ...] = ()) -> list[_Piece]:
    """Pieces of a lathed solid: bottom lid rows [0, bottom_end], side, top lid rows [top_start, K-1].

    Lids join the side smoothly unless their index is in `sharp`; other indices in `sharp` crease the side there
    (the UVs stay continuous across such a crease).
    """
    rings = _lathe_rings(profile, segments)
    cuts = [bottom_end] + sorted(k for k in sharp if bottom_end < k < top_start) + [top_start]
    bottom_group = 1 if bottom_end in sharp else 10                     # else: the first side band's group
    top_group = 2 if top_start in sharp else 10 + len(cuts) - 2         # else: the last side band's group
    pieces = [_ring_piece(rings[:bottom_end + 1], _disc_uv(profile[:bottom_end + 1], layout.bottom, segments, True),
                          bottom_group),
              _ring_piece(rings[top_start:], _disc_uv(profile[top_start:], layout.top, segments, False), top_group)]
    side_uv = _around_uv(profile[bottom_end:top_start + 1], layout.side, segments)
    for i, (k0, k1) in enumerate(zip(cuts[:-1], cuts[1:])):
        pieces.append(_ring_piece(rings[k0:k1 + 1], side_uv[k0 - bottom_end:k1 - bottom_end + 1], 10 + i))
    return pieces


def _part(name: str, pieces: list[_Piece], texture: np.ndarray, base_color, **extra) -> Part:
    v, f, uv, n = _assemble(pieces)
    return Part(name=name, vertices=v, faces=f, normals=n, uv=uv, texture=texture,
                base_color=tuple(float(c) for c in base_color), **extra)


def _centre(parts: list[Part]) -> tuple[Part, ...]:
    """Shift all parts together so the union's bounding box is centred at the origin."""
    v = np.concatenate([p.vertices for p in parts])
    mid = (v.min(axis=0) + v.max(axis=0)) / 2
    return tuple(replace(p, vertices=p.vertices - mid) for p in parts)


