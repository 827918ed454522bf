"""Make a Part renderable and simulatable: finite vertices, no degenerate or duplicate faces, welded duplicates,
consistent winding, unit normals that face the same way as the faces. Every fix is counted."""
from __future__ import annotations

from collections import Counter
from dataclasses import replace

import numpy as np
import trimesh

from datagen.assets.parts import Part

WELD_DECIMALS = 7          # vertices this close (0.1 um in metres, or file units) are one position


def position_index(vertices: np.ndarray) -> np.ndarray:
    """Index of each vertex's unique position: UV-seam and normal splits share a position."""
    _, inverse = np.unique(np.round(vertices, WELD_DECIMALS), axis=0, return_inverse=True)
    return inverse.ravel()


def _select_vertices(part: Part, keep: np.ndarray, faces: np.ndarray) -> Part:
    """Part with only vertices `keep` (bool mask or index array) and faces re-indexed to them."""
    idx = np.flatnonzero(keep) if keep.dtype == bool else keep
    remap = np.full(len(part.vertices), -1, dtype=np.int64)
    remap[idx] = np.arange(len(idx))
    pick = lambda a: None if a is None else a[idx]   # noqa: E731
    return replace(part, vertices=part.vertices[idx], faces=remap[faces], normals=pick(part.normals), uv=pick(part.uv),
                   colors=pick(part.colors))


def _smooth_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals over welded positions, so UV seams do not show as shading seams."""
    pos = position_index(vertices)
    tri = vertices[faces]
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])     # length = 2 x area
    acc = np.zeros((pos.max() + 1, 3))
    for corner in range(3):
        np.add.at(acc, pos[faces[:, corner]], face_n)
    n = acc[pos]
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.where(length > 1e-20, n / np.maximum(length, 1e-30), 0.0)


def repair_part(part: Part, counts: Counter) -> Part | None:
    """The repaired part, or None when nothing usable is left. `counts` collects what was fixed."""
    v = np.asarray(part.vertices, dtype=np.float64)
    f = np.asarray(part.faces, dtype=np.int64)
    # faces pointing at missing or non-finite vertices
    valid = np.all((f >= 0) & (f < len(v)), axis=1)
    finite = np.isfinite(v).all(axis=1)
    valid &= finite[np.clip(f, 0, len(v) - 1)].all(axis=1)
    counts["faces with bad vertex indices or non-finite vertices"] += int((~valid).sum())
    f = f[valid]
    # degenerate faces: repeated positions or zero area
    pos = position_index(np.where(finite[:, None], v, 0.0))
    p = pos[f]
    tri = v[f]
    area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    scale = max(float(np.ptp(v[finite], axis=0).max()), 1e-12) if finite.any() else 1.0
    degenerate = (p[:, 0] == p[:, 1]) | (p[:, 1] == p[:, 2]) | (p[:, 0] == p[:, 2]) | (area2 <= (1e-10 * scale) ** 2)
    counts["degenerate faces removed"] += int(degenerate.sum())
    f, p = f[~degenerate], p[~degenerate]
    # duplicate faces (same three positions, any order)
    _, first = np.unique(np.sort(p, axis=1), axis=0, return_index=True)
    counts["duplicate faces removed"] += int(len(f) - len(first))
    f = f[np.sort(first)]
    if len(f) == 0:
        return None
    used = np.zeros(len(v), dtype=bool)
    used[f.ravel()] = True
    part = _select_vertices(replace(part, vertices=v), used, f)
    part = _weld_duplicates(part, counts)
    part = _fix_winding(part, counts)
    return fix_normals(part, counts)


def _weld_duplicates(part: Part, counts: Counter) -> Part:
    """Merge vertices equal in position, uv and colour (true duplicates; UV seams stay split)."""
    keys = [np.round(part.vertices, WELD_DECIMALS)]
    if part.uv is not None:
        keys.append(np.round(part.uv, 6))
    if part.colors is not None:
        keys.append(np.round(part.colors, 4))
    _, first, inverse = np.unique(np.hstack(keys), axis=0, return_index=True, return_inverse=True)
    merged = len(part.vertices) - len(first)
    if merged == 0:
        return part
    counts["duplicate vertices welded"] += merged
    order = np.argsort(first)              # keep the file's vertex order
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    faces = rank[inverse.ravel()][part.faces]
    welded = _select_vertices(part, first[order], np.zeros((0, 3), dtype=np.int64))
    return replace(welded, faces=faces)


def _fix_winding(part: Part, counts: Counter) -> Part:
    """Make neighbouring faces agree (over welded positions), and closed surfaces face outward."""
    pos = position_index(part.vertices)
    welded = trimesh.Trimesh(np.zeros((pos.max() + 1, 3)), pos[part.faces], process=False)
    welded.vertices[pos] = part.vertices
    before = welded.faces.copy()
    trimesh.repair.fix_winding(welded)
    if welded.is_watertight and welded.volume < 0:
        welded.invert()
    flipped = np.any(np.asarray(welded.faces) != before, axis=1)
    counts["faces re-wound"] += int(flipped.sum())
    faces = part.faces.copy()
    faces[flipped] = faces[flipped][:, ::-1]
    return replace(part, faces=faces)


def fix_normals(part: Part, counts: Counter) -> Part:
    computed = _smooth_normals(part.vertices, part.faces)
    if part.normals is None:
        counts["parts with normals computed"] += 1
        normals = computed
    else:
        n = np.asarray(part.normals, dtype=np.float64)
        length = np.linalg.norm(n, axis=1)
        invalid = ~np.isfinite(length) | (length < 1e-8)
        counts["NaN or zero-length normals recomputed"] += int(invalid.sum())
        counts["non-unit normals normalised"] += int((~invalid & (np.abs(length - 1) > 1e-3)).sum())
        n = np.where(invalid[:, None], computed, n / np.where(invalid, 1.0, length)[:, None])
        against = np.einsum("ij,ij->i", n, computed) < 0     # file normal on the other side of its faces
        counts["normals facing against their faces flipped"] += int(against.sum())
        normals = np.where(against[:, None], -n, n)
    still_bad = np.linalg.norm(normals, axis=1) < 0.5       # isolated vertex of zero-area faces only
    normals[still_bad] = (0.0, 0.0, 1.0)
    return replace(part, normals=normals.astype(np.float32))


def topology_report(part: Part) -> dict[str, int]:
    """Edges shared by more than two faces and boundary edges, over welded positions (what trimesh calls watertight)."""
    pos = position_index(part.vertices)
    f = pos[part.faces]
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, uses = np.unique(edges, axis=0, return_counts=True)
    return {"non-manifold edges": int((uses > 2).sum()), "boundary edges": int((uses == 1).sum())}
