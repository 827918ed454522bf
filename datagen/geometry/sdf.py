"""Read a static Gazebo SDF model (boxes to collide with, meshes to render) and find a shelf's empty compartments.

Only what static scenery needs: collision <box>es, visual <mesh>es and a diffuse colour. Poses of the link and of
each collision/visual are applied; the <model><pose> is not, because callers place the model themselves.
"""
from __future__ import annotations

import functools
import itertools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from datagen.assets import Part
from datagen.assets.primitives import BOX_UV_METRES, CREASE_DEG, box_uv
from datagen.geometry.box import Box
from datagen.recipe.resources import resolve

DEFAULT_COLOR = (0.7, 0.7, 0.7)
SNAP_TOL = 2e-3   # rad; files write 1.5707 for pi/2, which would tilt a 2 m box by 0.2 mm and break axis alignment


@dataclass(frozen=True)
class SdfModel:
    name: str
    boxes: tuple[Box, ...]                  # collision boxes in the model frame, axis-aligned
    parts: tuple[Part, ...]                 # visual meshes in the model frame (metres)
    color: tuple[float, float, float]       # first visual's <material><diffuse> rgb


@dataclass(frozen=True)
class Cell:
    """Inner free space of one compartment: x across the face, y depth, z up; the opening is on the face side."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]


def read_sdf(path: str | Path) -> SdfModel:
    """The model in `path` (a path or a path form such as pybullet_data:kiva_shelf/model.sdf); parsed once per file
    version (resolved path + mtime), so callers may ask freely."""
    path = resolve(str(path)).resolve()
    try:
        mtime = path.stat().st_mtime_ns
    except OSError as e:
        raise FileNotFoundError(f"{path}: cannot read SDF ({e})") from e
    return _read_sdf(str(path), mtime)


@functools.lru_cache(maxsize=16)
def _read_sdf(path_str: str, _mtime: int) -> SdfModel:
    path = Path(path_str)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise ValueError(f"{path}: not a readable SDF file ({e})") from e
    model = root if root.tag == "model" else root.find(".//model")
    if model is None:
        raise ValueError(f"{path}: no <model> element")
    boxes: list[Box] = []
    parts: list[Part] = []
    colors: list[tuple[float, float, float]] = []
    for link in model.findall("link"):
        link_pose = _pose(link, path)
        for col in link.findall("collision"):
            boxes.append(_collision_box(col, link_pose, path))
        for vis in link.findall("visual"):
            color = _diffuse(vis, path)
            colors.append(color)
            parts.append(_visual_part(vis, link_pose @ _pose(vis, path), color, path))
    return SdfModel(name=model.get("name", path.parent.name), boxes=tuple(boxes), parts=tuple(parts),
                    color=colors[0] if colors else DEFAULT_COLOR)


def _floats(text: str | None, n: int, what: str, path: Path) -> np.ndarray:
    try:
        values = np.array([float(v) for v in (text or "").split()], dtype=np.float64)
    except ValueError:
        values = np.zeros(0)
    if len(values) != n:
        raise ValueError(f"{path}: {what} needs {n} numbers, got {text!r}")
    return values


def _snap(angle: float) -> float:
    """A multiple of pi/2 when within SNAP_TOL of one, so quarter turns written as 1.5707 stay exact permutations."""
    k = round(angle / (math.pi / 2))
    return k * (math.pi / 2) if abs(angle - k * (math.pi / 2)) <= SNAP_TOL else angle


def _pose(element: ET.Element, path: Path) -> np.ndarray:
    """4x4 transform of the element's own <pose> (x y z roll pitch yaw; R = Rz(yaw) Ry(pitch) Rx(roll))."""
    node = element.find("pose")
    matrix = np.eye(4)
    if node is None or not (node.text or "").strip():
        return matrix
    x, y, z, *rpy = _floats(node.text, 6, f"<pose> of <{element.tag} name={element.get('name')!r}>", path)
    (cr, sr), (cp, sp), (cy, sy) = ((math.cos(a), math.sin(a)) for a in map(_snap, rpy))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    rot = rz @ ry @ rx
    exact = np.round(rot)
    if np.allclose(rot, exact, atol=1e-12):   # quarter turns: drop cos(pi/2) ~ 6e-17 residue
        rot = exact
    matrix[:3, :3] = rot
    matrix[:3, 3] = (x, y, z)
    return matrix


def _collision_box(col: ET.Element, link_pose: np.ndarray, path: Path) -> Box:
    name = col.get("name")
    geometry = col.find("geometry")
    shapes = [g.tag for g in geometry] if geometry is not None else []
    size_node = geometry.find("box/size") if geometry is not None else None
    if shapes != ["box"] or size_node is None:
        raise ValueError(f"{path}: <collision name={name!r}> has geometry {shapes}; only <box> with <size> is read")
    size = _floats(size_node.text, 3, f"<box><size> of collision {name!r}", path)
    matrix = link_pose @ _pose(col, path)
    rot = matrix[:3, :3]
    if not (np.array_equal(np.abs(rot), np.abs(rot).round()) and np.count_nonzero(rot) == 3):
        raise ValueError(f"{path}: <collision name={name!r}> is not axis-aligned after its poses "
                         "(only quarter-turn rotations give a static axis-aligned box)")
    half = np.abs(rot) @ (size / 2)
    return Box(tuple(float(v) for v in matrix[:3, 3]), tuple(float(v) for v in half))


def _diffuse(vis: ET.Element, path: Path) -> tuple[float, float, float]:
    node = vis.find("material/diffuse")
    if node is None:
        return DEFAULT_COLOR
    values = (node.text or "").split()
    rgb = _floats(" ".join(values[:3]), 3, f"<diffuse> of visual {vis.get('name')!r}", path)
    return tuple(float(v) for v in np.clip(rgb, 0.0, 1.0))


def _visual_part(vis: ET.Element, matrix: np.ndarray, color: tuple[float, float, float], path: Path) -> Part:
    """The visual's mesh moved into the model frame, welded, with finite unit vertex normals: smooth across gentle
    bends, split at creases sharper than CREASE_DEG (a board's edges stay sharp)."""
    name = vis.get("name") or "visual"
    mesh_node = vis.find("geometry/mesh")
    uri = (mesh_node.findtext("uri") or "").strip() if mesh_node is not None else ""
    if not uri:
        raise ValueError(f"{path}: <visual name={name!r}> has no <mesh><uri>; only mesh visuals are read")
    rel = uri.split("://", 1)[1].split("/", 1)[-1] if uri.startswith("model://") else uri
    mesh_path = path.parent / rel
    if not mesh_path.is_file():
        raise FileNotFoundError(f"{path}: mesh {uri!r} of visual {name!r} not found at {mesh_path}")
    try:
        mesh = trimesh.load(mesh_path, force="mesh")
    except Exception as e:   # trimesh raises many types for a bad file
        raise ValueError(f"{path}: mesh {uri!r} of visual {name!r} could not be read ({e})") from e
    if len(mesh.faces) == 0:
        raise ValueError(f"{path}: mesh {uri!r} of visual {name!r} has no triangles")
    scale = mesh_node.findtext("scale")
    if scale and scale.strip():
        mesh.apply_transform(np.diag([*_floats(scale, 3, f"<scale> of visual {name!r}", path), 1.0]))
    mesh.apply_transform(matrix)
    mesh.merge_vertices()
    mesh.remove_unreferenced_vertices()
    mesh = trimesh.graph.smooth_shade(mesh, angle=np.radians(CREASE_DEG))
    normals = np.array(mesh.vertex_normals, dtype=np.float64)
    length = np.linalg.norm(normals, axis=1)
    bad = ~np.isfinite(length) | (length < 1e-12)
    if bad.any():   # degenerate neighbourhoods: borrow a face normal, else straight up
        fallback = np.tile([0.0, 0.0, 1.0], (len(normals), 1))
        face_normals = np.array(mesh.face_normals, dtype=np.float64)
        good_faces = np.isfinite(face_normals).all(axis=1) & (np.linalg.norm(face_normals, axis=1) > 0.5)
        fallback[mesh.faces[good_faces].ravel()] = np.repeat(face_normals[good_faces], 3, axis=0)   # any will do
        normals[bad] = fallback[bad]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    vertices = np.array(mesh.vertices, dtype=np.float64)
    faces = np.array(mesh.faces, dtype=np.int64)
    for a in (vertices, faces, normals):   # shared through the cache: nobody may edit them in place
        a.flags.writeable = False
    uv = box_uv(vertices, normals, BOX_UV_METRES)   # box-projected, metric: textures land at their own scale
    for a in (uv,):
        a.flags.writeable = False
    return Part(name=name, vertices=vertices, faces=faces, normals=normals, uv=uv, base_color=color)


def shelf_cells(model: SdfModel, face: str = "-y", min_size: float = 0.05) -> tuple[Cell, ...]:
    """Empty compartments on one face of a shelf, sorted by row from the bottom, then by x.

    Depth runs from the model's outer extent on that side to the nearest full-width upright panel between the faces
    (or the far extent). Rows lie between consecutive horizontal boards; each row is split at the uprights (walls,
    dividers) that cover most of its height. Any other box still reaching into a cell (a front lip standing above
    a board) is cut away on the side that keeps the larger cell, so every cell is free of collision boxes.
    """
    if face not in ("-y", "+y"):
        raise ValueError(f"face must be '-y' or '+y', got {face!r}")
    if not model.boxes:
        return ()
    centre = np.array([b.centre for b in model.boxes], dtype=np.float64)
    half = np.array([b.half for b in model.boxes], dtype=np.float64)
    lo, hi = centre - half, centre + half
    if face == "+y":   # mirror y so the face is always at min y; mirrored back at the end
        lo[:, 1], hi[:, 1] = -hi[:, 1], -lo[:, 1]
    size = hi - lo
    thin = np.argmin(size, axis=1)
    mlo, mhi = lo.min(axis=0), hi.max(axis=0)
    width, depth, height = mhi - mlo
    front = mlo[1]
    mid = (lo[:, 1] + hi[:, 1]) / 2
    panel = ((thin == 1) & (size[:, 0] >= 0.9 * width) & (size[:, 2] >= 0.5 * height)
             & (mid > mlo[1] + 0.25 * depth) & (mid < mhi[1] - 0.25 * depth))
    back = lo[panel, 1].min() if panel.any() else mhi[1]
    in_depth = (lo[:, 1] < back) & (hi[:, 1] > front)
    is_board = in_depth & (thin == 2) & (size[:, 0] >= 0.5 * width)
    boards = _merge([(lo[i, 2], hi[i, 2]) for i in np.flatnonzero(is_board)])
    uprights = np.flatnonzero(in_depth & (thin == 0))
    cells: list[tuple[int, float, np.ndarray, np.ndarray]] = []
    for row, ((_, z0), (z1, _)) in enumerate(itertools.pairwise(boards)):
        covering = [i for i in uprights if min(hi[i, 2], z1) - max(lo[i, 2], z0) >= 0.5 * (z1 - z0)]
        walls = _merge([(lo[i, 0], hi[i, 0]) for i in covering])
        for (_, x0), (x1, _) in itertools.pairwise(walls):
            cell = _clear(np.array([x0, front, z0]), np.array([x1, back, z1]), lo, hi)
            if cell is not None and (cell[1] - cell[0] >= min_size).all():
                cells.append((row, float(cell[0][0]), *cell))
    out = []
    for _, _, clo, chi in sorted(cells, key=lambda c: c[:2]):
        if face == "+y":
            clo, chi = clo.copy(), chi.copy()
            clo[1], chi[1] = -chi[1], -clo[1]
        out.append(Cell(tuple(float(v) for v in clo), tuple(float(v) for v in chi)))
    return tuple(out)


def _merge(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Sorted union of closed intervals (duplicated or touching boards count as one)."""
    merged: list[list[float]] = []
    for a, b in sorted(intervals):
        if merged and a <= merged[-1][1] + 1e-9:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged]


def _clear(clo: np.ndarray, chi: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Shrink the cell until no box reaches into it; each intruder is cut off on the side keeping most volume."""
    for blo, bhi in zip(lo, hi):
        if not ((np.minimum(chi, bhi) - np.maximum(clo, blo)) > 1e-9).all():
            continue
        options = []
        for axis in range(3):
            if blo[axis] > clo[axis]:
                options.append((clo, np.where(np.arange(3) == axis, blo, chi)))
            if bhi[axis] < chi[axis]:
                options.append((np.where(np.arange(3) == axis, bhi, clo), chi))
        if not options:
            return None
        clo, chi = max(options, key=lambda o: float(np.prod(o[1] - o[0])))
    return clo, chi
