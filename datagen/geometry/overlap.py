"""Interpenetration of the meshes a scene renders, as its poses place them: what the camera would see two solids
share. Physics collides simplified hulls; this measures the render meshes themselves, so it catches what the hulls
hide (a scan reaching past its hull, an item sunk into a shelf board the collision boxes do not follow).

Each item (with its packaging: film, shell and card are its outermost surface), each static container (tote,
shelf, table) and the floor is a body. Points are spread over every item's and container's render surface
(solids.surface_samples: corners plus random points, one per SPACING^2) and each point's depth inside every other
body's solids is taken; the penetration of a pair is its deepest point. How "inside" is decided (solids.py): the
exact plane test for convex pieces, the nearest face's side on closed surfaces, and the generalised winding number
elsewhere, so an open scan (pybullet's mug) still has an inside; the render mesh itself, not its collision hulls,
which reach up to 2 mm inside it (collision.reduced_hull) and bridge its concavities. Containers are sampled too,
near the items only: a 3 mm fabric wall cutting into an item holds item points at most 1.5 mm deep, while the
wall's own points lie as deep as the cut. Open pieces of scenery (the Kiva pod's fabric dividers) have no inside;
their own points still measure any cut into an item. Container against container (a shelf's bins and frame, a
table's legs) and an item against its own packaging are not compared.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from datagen.assets import Catalog
from datagen.geometry.barriers import PACKAGING_KINDS, barrier_part
from datagen.geometry.objects import object_geometry
from datagen.geometry.solids import HalfSpace, MeshSolid, SphereSolid, surface_samples
from datagen.geometry.transforms import apply, rigid
from datagen.spec.models import SceneSpec

SPACING = 0.002         # m: about one sampled point per 4 mm^2 of render surface (0.5 mm gave the same figures)
MAX_PENETRATION = 0.002  # m two render meshes may share (tests, `datagen verify --overlap`; docs/testing.md)
SAMPLE_SEED = 23        # the points' own seed, mixed with each body's instance id: same scene, same points
FLOOR_ID = -1           # the floor plane's body id in results (its instance id 0 is also "no object" in masks)


@dataclass(frozen=True)
class Overlap:
    source: int         # instance id whose render surface reaches into target (an item, or a container)
    target: int         # instance id of the body it reaches into (FLOOR_ID: the floor plane)
    depth: float        # m, the deepest sampled point of source's surface inside target


@dataclass
class Body:
    instance_id: int
    role: str                                  # item, container or floor
    solids: list                               # what the others must stay out of
    triangles: np.ndarray | None               # (F, 3, 3) render surface in world coordinates, to sample
    lo: np.ndarray = None                      # world bounding box of the solids
    hi: np.ndarray = None

    def __post_init__(self):
        self.lo = np.min([s.lo for s in self.solids], axis=0, initial=np.inf)      # empty when no solid
        self.hi = np.max([s.hi for s in self.solids], axis=0, initial=-np.inf)

    def deepest(self, points: np.ndarray) -> float:
        """The deepest of the points inside any of the body's solids (m, 0 when none is inside)."""
        best = 0.0
        for solid in self.solids:
            best = solid.deepest(points, best)
        return best


def component_solids(triangles: np.ndarray, closed_only: bool = False) -> list[MeshSolid]:
    """One solid per connected piece of a render surface (a bottle's cap, a part of a shelf model): convex pieces
    then take the plane test. Flat pieces (a single board face) enclose nothing and are left out, as are
    inward-facing ones (a hard shell's inner wall), so a shell counts filled: nothing else may enter the package.
    `closed_only` leaves out open pieces too (scenery's sheets: the Kiva pod's fabric dividers)."""
    mesh = trimesh.Trimesh(triangles.reshape(-1, 3), np.arange(3 * len(triangles)).reshape(-1, 3))
    solids = []
    for piece in mesh.split(only_watertight=False) if mesh.body_count > 1 else [mesh]:
        corners = np.asarray(piece.triangles).reshape(-1, 3)
        if np.linalg.matrix_rank(corners - corners.mean(axis=0), tol=1e-9) < 3:
            continue
        if piece.is_watertight and _signed_volume(np.asarray(piece.triangles)) < 0:
            continue
        if closed_only and not piece.is_watertight:
            continue
        solids.append(MeshSolid(np.asarray(piece.triangles)))
    return solids


def _signed_volume(triangles: np.ndarray) -> float:
    return float(np.einsum("ij,ij->i", triangles[:, 0], np.cross(triangles[:, 1], triangles[:, 2])).sum() / 6)


def box_solids(boxes, pose: np.ndarray) -> list[MeshSolid]:
    """A tote's or a shelf's boxes, each its own convex solid: they are exactly what renders (objects.boxes_part),
    and splitting the render mesh by connectivity would fuse boxes that share a corner."""
    return [MeshSolid(np.asarray(trimesh.creation.box(2 * np.asarray(b.half), pose @ rigid(None, b.centre)).triangles))
            for b in boxes]


def _world_triangles(parts, pose: np.ndarray) -> np.ndarray:
    return np.vstack([apply(pose, part.vertices)[part.faces] for part in parts])


def scene_bodies(spec: SceneSpec, catalog: Catalog) -> list[Body]:
    """Items (with their packaging), containers and the floor, as placed in the spec."""
    bodies = []
    for obj in spec.objects:
        if obj.role == "packaging":       # drawn with the item it wraps
            continue
        pose = np.asarray(obj.pose, dtype=np.float64)
        geo = object_geometry(obj, catalog)
        if geo.sphere_radius is not None:
            solids, triangles = [SphereSolid(pose[:3, 3], geo.sphere_radius)], None
        elif obj.primitive is not None and obj.primitive.type in ("tote", "boxes"):
            solids, triangles = box_solids(geo.boxes, pose), _world_triangles(geo.parts, pose)
        else:
            triangles = _world_triangles(geo.parts, pose)
            # an open scan still has an inside (winding numbers); an open sheet of scenery has none, and its own
            # sampled points measure any cut into an item
            solids = component_solids(triangles, closed_only=obj.role == "container")
        if obj.role == "item":
            wraps = [barrier_part(b, spec, catalog) for b in spec.barriers
                     if b.item_id == obj.instance_id and b.kind in PACKAGING_KINDS]
            for wrap in wraps:
                solids += component_solids(wrap.vertices[wrap.faces])
            if wraps:
                parts = [wrap.vertices[wrap.faces] for wrap in wraps]
                triangles = np.vstack(parts if triangles is None else [triangles, *parts])
        bodies.append(Body(obj.instance_id, obj.role, solids, triangles))
    floor = spec.floor
    bodies.append(Body(FLOOR_ID, "floor", [HalfSpace(floor.normal, floor.height)], None))
    return bodies


def _surface(body: Body, near: list[Body], spacing: float) -> np.ndarray:
    """Sampled points of a body's render surface. A container's are taken only on its triangles that reach into
    some item's bounding box (a shelf has square metres of wall, nearly all of it far from any item)."""
    rng = np.random.default_rng([SAMPLE_SEED, body.instance_id])
    if body.triangles is None:                 # an analytic sphere
        return body.solids[0].surface(spacing, rng)
    triangles = body.triangles
    if body.role == "container":
        lo, hi = triangles.min(axis=1), triangles.max(axis=1)
        keep = np.zeros(len(triangles), dtype=bool)
        for other in near:
            keep |= ((lo <= other.hi) & (hi >= other.lo)).all(axis=1)
        triangles = triangles[keep]
        if not len(triangles):
            return np.zeros((0, 3))
    return surface_samples(triangles, spacing, rng)


def render_overlaps(spec: SceneSpec, catalog: Catalog, spacing: float = SPACING) -> tuple[Overlap, ...]:
    """Every pair whose render meshes interpenetrate in this (settled) spec, deepest first."""
    bodies = scene_bodies(spec, catalog)
    items = [b for b in bodies if b.role == "item"]
    found = []
    for source in bodies:
        if source.role == "floor":
            continue
        targets = [t for t in bodies if t is not source and (source.role == "item" or t.role == "item")]
        points = _surface(source, items, spacing)
        for target in targets:
            inside = ((points >= target.lo) & (points <= target.hi)).all(axis=1)
            if not inside.any():
                continue
            depth = target.deepest(points[inside])
            if depth > 0:
                found.append(Overlap(source.instance_id, target.instance_id, depth))
    return tuple(sorted(found, key=lambda o: -o.depth))


def deepest_overlap(spec: SceneSpec, catalog: Catalog, spacing: float = SPACING) -> float:
    """The deepest render-mesh interpenetration of the scene (m, 0 when none)."""
    found = render_overlaps(spec, catalog, spacing)
    return found[0].depth if found else 0.0
