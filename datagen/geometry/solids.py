"""How deep points lie inside rendered solids: a triangle mesh (scans may be open), an analytic sphere, the floor's
half space; and points spread over each one's surface. What the render-mesh overlap check measures with.

A point's depth inside a mesh is its exact distance to the nearest triangle (trimesh's point-triangle closest point,
over the triangles whose bounding boxes could hold a nearer point), when it is inside. Inside a closed surface is the side
of the nearest face, where the nearest surface point lies inside a face; everywhere else, and on every open
surface, it is the generalised winding number (Jacobson et al. 2013: the solid angle the triangles subtend, over
4 pi) above 1/2. Not ray parity: an imported scan may keep holes or cracks (pybullet's mug is not watertight), and
the winding number still reads about 1 inside such a surface and 0 outside, where a ray's parity flips through a
hole.
"""
from __future__ import annotations

import math

import numpy as np
import trimesh
from scipy.spatial import cKDTree

PAIRS_PER_CHUNK = 100_000     # point x triangle pairs per numpy pass: under 1 MB per temporary array
WINDING_BATCH = 32            # points whose winding number is taken between checks of the bound
FACE_INTERIOR = 1e-6          # barycentric margin: a nearest point closer to an edge takes the winding number


def winding_numbers(triangles: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Generalised winding number of each point with respect to the (F, 3, 3) triangles: 1 inside a closed,
    outward-facing surface, 0 outside, in between near holes. Costs about 60 ns per point-triangle pair."""
    out = np.zeros(len(points))
    t = [np.ascontiguousarray(triangles[:, i, j]) for i in range(3) for j in range(3)]
    step = max(1, PAIRS_PER_CHUNK // max(1, len(triangles)))
    for k in range(0, len(points), step):
        p = points[k:k + step]
        px, py, pz = p[:, 0:1], p[:, 1:2], p[:, 2:3]
        ax, ay, az, bx, by, bz, cx, cy, cz = (t[i] - (px, py, pz)[i % 3] for i in range(9))
        la, lb, lc = (np.sqrt(x * x + y * y + z * z) for x, y, z in ((ax, ay, az), (bx, by, bz), (cx, cy, cz)))
        # Van Oosterom & Strackee: tan(omega / 2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|)
        det = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)
        div = (la * lb * lc + (ax * bx + ay * by + az * bz) * lc + (ax * cx + ay * cy + az * cz) * lb
               + (bx * cx + by * cy + bz * cz) * la)
        out[k:k + step] = np.arctan2(det, div).sum(axis=1) / (2 * math.pi)
    return out


class NearestTriangle:
    """Exact nearest points on a surface. The distance u to one triangle (the one whose centroid is nearest, from
    a k-d tree) bounds the nearest triangle's; a triangle whose bounding box lies farther than u cannot be nearer,
    so only the others get the exact point-triangle test (boxes stay tight on a shelf board's long thin faces,
    where centroid balls would not)."""

    def __init__(self, triangles: np.ndarray):
        self.triangles = triangles
        self.lo, self.hi = triangles.min(axis=1), triangles.max(axis=1)
        self.tree = cKDTree(triangles.mean(axis=1))

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(distance, nearest triangle, nearest point) of each point."""
        first = self.tree.query(points)[1]
        bound = np.linalg.norm(trimesh.triangles.closest_point(self.triangles[first], points) - points, axis=1)
        owner, faces = [], []
        step = max(1, PAIRS_PER_CHUNK // len(self.triangles))
        for k in range(0, len(points), step):
            p = points[k:k + step, None, :]
            gap = np.maximum(np.maximum(self.lo - p, p - self.hi), 0.0)
            o, f = np.nonzero(np.einsum("pfi,pfi->pf", gap, gap) <= bound[k:k + step, None] ** 2)
            owner.append(o + k)
            faces.append(f)
        owner, faces = np.concatenate(owner), np.concatenate(faces)
        closest = trimesh.triangles.closest_point(self.triangles[faces], points[owner])
        d = np.linalg.norm(closest - points[owner], axis=1)
        order = np.lexsort((d, owner))
        first = order[np.searchsorted(owner[order], np.arange(len(points)))]
        return d[first], faces[first], closest[first]


def surface_samples(triangles: np.ndarray, spacing: float, rng: np.random.Generator) -> np.ndarray:
    """The triangles' corners and area-weighted random points, one per spacing^2 of area on average: the
    corners catch tips and edges, the random points the inside of large faces pressed into something."""
    corners = np.unique(triangles.reshape(-1, 3), axis=0)
    count = int(math.ceil(float(trimesh.triangles.area(triangles).sum()) / spacing**2))
    if count == 0:
        return corners
    mesh = trimesh.Trimesh(triangles.reshape(-1, 3), np.arange(3 * len(triangles)).reshape(-1, 3), process=False)
    points, _ = trimesh.sample.sample_surface(mesh, count, seed=rng)
    return np.vstack([corners, points])


class MeshSolid:
    """The solid a triangle surface encloses (world coordinates). Points outside its convex hull are outside it,
    which settles most points with plane tests; inside a convex surface (cans, cartons, boxes) the depth is the
    nearest face plane's distance. Otherwise the depth is the distance to the nearest triangle, for points
    inside: on a closed surface a point whose nearest surface point lies inside a face is on the side that
    face's normal says (exact, and cheap); the rest, and every point of an open surface, take the winding number."""

    def __init__(self, triangles: np.ndarray):
        self.triangles = np.asarray(triangles, dtype=np.float64)
        corners = self.triangles.reshape(-1, 3)
        self.lo, self.hi = corners.min(axis=0), corners.max(axis=0)
        hull = trimesh.convex.convex_hull(corners)
        self._normals = np.asarray(hull.face_normals)
        self._offsets = np.einsum("ij,ij->i", self._normals, np.asarray(hull.triangles)[:, 0])
        merged = trimesh.Trimesh(corners, np.arange(len(corners)).reshape(-1, 3))
        self.convex, self.closed = merged.is_convex, merged.is_watertight and merged.is_winding_consistent
        self._nearest = None

    def deepest(self, points: np.ndarray, beyond: float = 0.0) -> float:
        """The largest depth (m) of any of the points inside, or `beyond` when none lies deeper than that.

        A point's depth inside the mesh is at most its depth inside the hull and at most its distance to the
        surface (both cheap), so winding numbers are taken deepest bound first, and stop as soon as no remaining
        point could beat the deepest found."""
        box = np.flatnonzero(((points >= self.lo) & (points <= self.hi)).all(axis=1))
        bound = (self._offsets - points[box] @ self._normals.T).min(axis=1, initial=np.inf)   # depth in the hull
        near = bound > beyond
        if self.convex or not near.any():
            return float(bound[near].max(initial=beyond))
        if self._nearest is None:
            self._nearest = NearestTriangle(self.triangles)
        candidates = points[box[near]]
        distance, face, closest = self._nearest.query(candidates)
        best, unsure = beyond, np.ones(len(candidates), dtype=bool)
        if self.closed:
            tri = self.triangles[face]
            on_face = trimesh.triangles.points_to_barycentric(tri, closest).min(axis=1) > FACE_INTERIOR
            normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
            behind = np.einsum("ij,ij->i", candidates - closest, normal) < 0
            best = float(distance[on_face & behind].max(initial=best))
            unsure = ~on_face
        order = np.flatnonzero(unsure)[np.argsort(-distance[unsure])]
        for k in range(0, len(order), WINDING_BATCH):
            batch = order[k:k + WINDING_BATCH]
            if distance[batch[0]] <= best:
                break
            inside = winding_numbers(self.triangles, candidates[batch]) > 0.5
            best = max(best, float(distance[batch][inside].max(initial=best)))
        return best

    def surface(self, spacing: float, rng: np.random.Generator) -> np.ndarray:
        return surface_samples(self.triangles, spacing, rng)


class SphereSolid:
    """An analytic sphere (primitive spheres render as Mitsuba's exact sphere, not as their tessellation)."""

    def __init__(self, centre: np.ndarray, radius: float):
        self.centre, self.radius = np.asarray(centre, dtype=np.float64), float(radius)
        self.lo, self.hi = self.centre - self.radius, self.centre + self.radius

    def deepest(self, points: np.ndarray, beyond: float = 0.0) -> float:
        return float(np.max(self.radius - np.linalg.norm(points - self.centre, axis=1), initial=beyond))

    def surface(self, spacing: float, rng: np.random.Generator) -> np.ndarray:
        directions = rng.normal(size=(int(math.ceil(4 * math.pi * self.radius**2 / spacing**2)), 3))
        return self.centre + self.radius * directions / np.linalg.norm(directions, axis=1, keepdims=True)


class HalfSpace:
    """The floor: everything below the plane n.x = height."""

    def __init__(self, normal, height: float):
        self.normal = np.asarray(normal, dtype=np.float64) / np.linalg.norm(normal)
        self.height = float(height)
        self.lo, self.hi = np.full(3, -np.inf), np.full(3, np.inf)

    def deepest(self, points: np.ndarray, beyond: float = 0.0) -> float:
        return float(np.max(self.height - points @ self.normal, initial=beyond))
