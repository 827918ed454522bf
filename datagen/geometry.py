"""Object geometry in object coordinates, shared by physics and rendering so both see the same shape."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from .assets import Catalog, MeshData, clean_mesh, load_mesh, primitive_mesh
from .spec import ObjectSpec, Primitive


@dataclass(frozen=True)
class Box:
    centre: tuple[float, float, float]
    half: tuple[float, float, float]


@dataclass(frozen=True)
class ObjectGeometry:
    mesh: MeshData                     # triangles in object coordinates (scale applied)
    sphere_radius: float | None = None  # analytic sphere: render and collide as the exact sphere
    boxes: tuple[Box, ...] = ()         # static boxes (the tote), for collision


def tote_boxes(inner: tuple[float, float, float], t: float) -> tuple[Box, ...]:
    """Floor slab and four walls; the origin is the centre of the inner floor's top face."""
    x, y, h = (float(v) for v in inner)
    return (
        Box((0.0, 0.0, -t / 2), (x / 2 + t, y / 2 + t, t / 2)),
        Box((x / 2 + t / 2, 0.0, h / 2), (t / 2, y / 2 + t, h / 2)),
        Box((-x / 2 - t / 2, 0.0, h / 2), (t / 2, y / 2 + t, h / 2)),
        Box((0.0, y / 2 + t / 2, h / 2), (x / 2, t / 2, h / 2)),
        Box((0.0, -y / 2 - t / 2, h / 2), (x / 2, t / 2, h / 2)),
    )


def boxes_mesh(boxes: tuple[Box, ...]) -> MeshData:
    parts = [trimesh.creation.box(extents=2 * np.asarray(b.half), transform=trimesh.transformations.translation_matrix(b.centre))
             for b in boxes]
    return clean_mesh(trimesh.util.concatenate(parts), "tote")


def primitive_geometry(p: Primitive) -> ObjectGeometry:
    if p.type == "tote":
        boxes = tote_boxes(p.inner_size, p.wall_thickness)
        return ObjectGeometry(boxes_mesh(boxes), boxes=boxes)
    if p.type == "sphere":
        return ObjectGeometry(primitive_mesh("sphere", (2 * p.radius,) * 3), sphere_radius=p.radius)
    if p.type == "box":
        return ObjectGeometry(primitive_mesh("box", p.size))
    if p.type == "cylinder":
        return ObjectGeometry(primitive_mesh("cylinder", (2 * p.radius, 2 * p.radius, p.height)))
    raise ValueError(f"unknown primitive {p.type!r}")


def object_geometry(obj: ObjectSpec, catalog: Catalog) -> ObjectGeometry:
    if obj.primitive is not None:
        return primitive_geometry(obj.primitive)
    if obj.asset_id not in catalog.entries:
        raise KeyError(f"scene object {obj.instance_id}: asset {obj.asset_id!r} is not in the catalog")
    base = load_mesh(catalog.entries[obj.asset_id])
    return ObjectGeometry(MeshData(base.vertices * obj.scale, base.faces, base.normals))
