"""Bands draped over the items they touch: a stretched band pushed by an item from behind wraps its front, so its
centre line becomes the taut string in front of the item's surface (barriers.band_front). Recorded as the band's
`contacts`, the few (x, y) points the string must pass in front of, so its geometry stays a function of its
params (scene.json re-renders it exactly)."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import trimesh

from datagen.assets import Catalog
from datagen.geometry.barriers import band_front, front_chain
from datagen.geometry.objects import object_geometry
from datagen.geometry.transforms import apply
from datagen.spec.models import BarrierSpec, ObjectSpec

CLEARANCE = 0.0015      # m between a draped band's surface and the item it wraps


def _slab_points(mesh: trimesh.Trimesh, z_lo: float, z_hi: float) -> np.ndarray:
    """The vertices of a mesh's part between two heights, cut edges included (so a face crossing the slab with
    no vertex in it still counts)."""
    inside = mesh.vertices[(mesh.vertices[:, 2] >= z_lo) & (mesh.vertices[:, 2] <= z_hi)]
    cuts = []
    for height in (z_lo, z_hi):
        lines = trimesh.intersections.mesh_plane(mesh, (0.0, 0.0, 1.0), (0.0, 0.0, height))
        if len(lines):
            cuts.append(np.asarray(lines).reshape(-1, 3))
    return np.vstack([inside, *cuts]) if cuts else np.asarray(inside)


def band_contacts(params: dict, meshes: list[trimesh.Trimesh]) -> list[list[float]]:
    """The (x, y) points a band must pass in front of so that none of `meshes` (world) reaches its surface: item
    surface points within its height (its width, sag and twist all counted) pushed forward by the clearance its
    half-thickness, its twisted half-width and CLEARANCE need. Only the taut string's kinks are kept."""
    (x0, _, z0), x1 = params["start"], params["end"][0]
    half = params["width"] / 2
    lean = half * abs(math.sin(math.radians(params["twist_deg"])))      # how far a twisted edge reaches forward
    reach = params["thickness"] / 2 + lean + CLEARANCE
    z_lo, z_hi = z0 - params["sag"] - half - CLEARANCE, z0 + half + CLEARANCE
    points = []
    for mesh in meshes:
        lo, hi = mesh.bounds
        if hi[2] < z_lo or lo[2] > z_hi or hi[0] < x0 or lo[0] > x1:
            continue
        p = _slab_points(mesh, z_lo, z_hi)
        p = p[(p[:, 0] >= x0) & (p[:, 0] <= x1)]
        if len(p):
            points.append(np.c_[p[:, 0], p[:, 1] - reach])
    if not points:
        return []
    pts = np.vstack(points)
    pts = pts[pts[:, 1] < band_front(dict(params, contacts=[]), pts[:, 0])]     # the bow already clears the rest
    if not len(pts):
        return []
    y0 = params["start"][1]
    chain = front_chain([(x0, y0), (x1, y0), *map(tuple, pts)])
    return [[float(x), float(y)] for x, y in chain[1:-1] if y < y0]


def item_mesh(obj: ObjectSpec, catalog: Catalog) -> trimesh.Trimesh:
    """An item's render surface in world coordinates, as one mesh (its render parts only: no collision hulls)."""
    if obj.primitive is not None:
        parts = object_geometry(obj, catalog).parts
    else:
        parts = [replace(p, vertices=p.vertices * obj.scale) for p in catalog.stored(obj.asset_id).parts]
    pose = np.asarray(obj.pose, dtype=np.float64)
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    return trimesh.Trimesh(np.vstack([apply(pose, p.vertices) for p in parts]),
                           np.vstack([p.faces + o for p, o in zip(parts, offsets)]), process=False)


def drape_bands(barriers, objects, catalog: Catalog) -> tuple[BarrierSpec, ...]:
    """The barriers with every elastic band's contacts set from the items as they are posed now."""
    barriers = tuple(barriers)
    if not any(b.kind == "elastic_band" for b in barriers):
        return barriers
    meshes = [item_mesh(o, catalog) for o in objects if o.role == "item"]
    return tuple(b.model_copy(update={"params": dict(b.params, contacts=band_contacts(b.params, meshes))})
                 if b.kind == "elastic_band" else b for b in barriers)
