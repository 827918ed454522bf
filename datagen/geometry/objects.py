"""Object geometry in object coordinates, shared by physics and rendering so both see the same shape."""
from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import trimesh

from datagen.assets import AssetError, Catalog, Part, primitive_part
from datagen.assets.collision import reduced_hull
from datagen.assets.inertia import MassProperties, mass_properties
from datagen.assets.primitives import BOX_UV_METRES, box_uv
from datagen.geometry.box import Box
from datagen.geometry.sdf import read_sdf
from datagen.spec.models import ObjectSpec, Primitive

PRIMITIVE_DENSITY = 400.0   # kg/m^3 for analytic primitives (no category table entry needed)


@dataclass(frozen=True)
class ObjectGeometry:
    parts: tuple[Part, ...]                      # render triangles in object coordinates (scale applied)
    texture_files: tuple[Path | None, ...]       # per part, for Mitsuba's bitmap texture
    hulls: tuple[np.ndarray, ...] = ()           # convex collision pieces (reduced_hull), object coordinates
    mass: MassProperties | None = None           # None for static scenery
    sphere_radius: float | None = None           # analytic sphere: render and collide as the exact sphere
    boxes: tuple[Box, ...] = ()                  # static boxes (the tote), for collision

    @property
    def vertices(self) -> np.ndarray:
        return np.vstack([p.vertices for p in self.parts])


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


def boxes_part(boxes: tuple[Box, ...], uv_unit: float | None = None) -> Part:
    """One mesh of several boxes, box-projected uv over the whole (one texel density on every box), in units of
    the largest extent or of `uv_unit` metres."""
    parts = [primitive_part("box", tuple(2 * np.asarray(b.half))) for b in boxes]
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    vertices = np.vstack([p.vertices + b.centre for p, b in zip(parts, boxes)])
    normals = np.vstack([p.normals for p in parts])
    return Part(name="boxes", vertices=vertices, faces=np.vstack([p.faces + o for p, o in zip(parts, offsets)]),
                normals=normals, uv=box_uv(vertices, normals, uv_unit))


def _solid(part: Part, **kw) -> ObjectGeometry:
    hull = np.asarray(trimesh.convex.convex_hull(part.vertices).vertices)
    return ObjectGeometry((part,), (None,), hulls=(reduced_hull(hull),), mass=mass_properties([hull], PRIMITIVE_DENSITY),
                          **kw)


@functools.lru_cache(maxsize=256)
def primitive_geometry(p: Primitive) -> ObjectGeometry:
    """Geometry of an analytic primitive. Cached: one scene asks for each of its primitives in physics, in the
    containment checks, in the scene build and in ground truth. Its arrays are read-only, as the cache is shared."""
    geo = _primitive_geometry(p)
    for part in geo.parts:
        for array in (part.vertices, part.faces, part.normals, part.uv, part.colors):
            if isinstance(array, np.ndarray):
                array.flags.writeable = False
    for hull in geo.hulls:
        hull.flags.writeable = False
    return geo


def _primitive_geometry(p: Primitive) -> ObjectGeometry:
    if p.type == "tote":
        boxes = tote_boxes(p.inner_size, p.wall_thickness)
        return ObjectGeometry((boxes_part(boxes),), (None,), boxes=boxes)
    if p.type == "boxes":
        boxes = tuple(Box(tuple(c), tuple(h)) for c, h in p.boxes)
        # metric uv: a pod's fabric weave keeps its thread size on any shelf (materials/pod_textures.py)
        return ObjectGeometry((boxes_part(boxes, BOX_UV_METRES),), (None,), boxes=boxes)
    if p.type == "sdf":
        model = read_sdf(p.path)
        return ObjectGeometry(model.parts, (None,) * len(model.parts), boxes=model.boxes)
    if p.type == "sphere":
        return _solid(primitive_part("sphere", (2 * p.radius,) * 3), sphere_radius=p.radius)
    if p.type == "box":   # static boxes (shelf frames) collide as their box
        return _solid(primitive_part("box", p.size), boxes=(Box((0.0, 0.0, 0.0), tuple(s / 2 for s in p.size)),))
    if p.type == "cylinder":
        return _solid(primitive_part("cylinder", (2 * p.radius, 2 * p.radius, p.height)))
    raise ValueError(f"unknown primitive {p.type!r}")


def scaled_mass(m, s: float) -> MassProperties:
    """Mass properties of the same solid scaled uniformly by s (density unchanged)."""
    return MassProperties(m.mass * s**3, m.volume * s**3, np.asarray(m.com) * s, np.asarray(m.inertia) * s**5,
                          np.asarray(m.axes))


def object_geometry(obj: ObjectSpec, catalog: Catalog) -> ObjectGeometry:
    if obj.primitive is not None:
        return primitive_geometry(obj.primitive)
    stored = catalog.stored(obj.asset_id)
    if obj.asset_key is not None and stored.entry.import_key != obj.asset_key:
        raise AssetError(f"scene object {obj.instance_id}: asset {obj.asset_id!r} in {stored.folder} was re-imported "
                         f"since this scene was made (import key {stored.entry.import_key} != {obj.asset_key})")
    s = obj.scale
    m = stored.entry.mass
    mass = MassProperties(m.mass, m.volume, np.asarray(m.com), np.asarray(m.inertia), np.asarray(m.axes).T)
    return ObjectGeometry(
        parts=tuple(replace(p, vertices=p.vertices * s) for p in stored.parts),
        texture_files=stored.texture_files,
        hulls=tuple(h * s for h in stored.physics_hulls),
        mass=scaled_mass(mass, s),
    )
