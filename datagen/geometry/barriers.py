"""Barrier geometry in world coordinates: a pure function of a BarrierSpec's kind and params (and, for packaging,
of the wrapped item's mesh and pose)."""
from __future__ import annotations

import dataclasses

import numpy as np
import trimesh

from datagen.assets import Part
from datagen.geometry.objects import object_geometry
from datagen.geometry.packaging import as_part, package_mesh
from datagen.geometry.transforms import apply
from datagen.spec.models import BarrierSpec, SceneSpec

PACKAGING_KINDS = ("soft_wrap", "hard_shell", "card")   # shapes made around an item (physics collides them)
BAND_SEGMENTS = 64          # quads along a band: smooth sag and twist at 2448 px across a bay


def band_front(params: dict, x: np.ndarray) -> np.ndarray:
    """World y of a band's centre line at x: its bow curve (towards the camera, -y, by `bow` at the middle), and
    where its `contacts` (points it is pushed in front of: band_drape.py) lie further forward, the taut string
    over them: the -y side of their convex hull with the anchors."""
    x0, x1, y0 = params["start"][0], params["end"][0], params["start"][1]
    t = np.clip((np.asarray(x, dtype=np.float64) - x0) / (x1 - x0), 0.0, 1.0)
    front = y0 - 4 * t * (1 - t) * params["bow"]
    contacts = params.get("contacts") or []
    if contacts:
        chain = front_chain([(x0, y0), (x1, y0), *[tuple(c) for c in contacts]])
        front = np.minimum(front, np.interp(x, chain[:, 0], chain[:, 1]))
    return front


def front_chain(points) -> np.ndarray:
    """The -y chain of the convex hull of 2-D (x, y) points, from the smallest x to the largest (Andrew's
    monotone chain): a string pulled taut in front of all of them."""
    pts = sorted(set((float(x), float(y)) for x, y in points))
    chain: list[tuple[float, float]] = []
    for p in pts:
        while len(chain) >= 2:
            (ax, ay), (bx, by) = chain[-2], chain[-1]
            if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) <= 0:   # b is not in front of a-p: drop it
                chain.pop()
            else:
                break
        chain.append(p)
    return np.array(chain)


def band_part(params: dict) -> Part:
    """An elastic band stretched from `start` to `end` (world, its anchors at the container's sides): a ribbon
    `width` tall whose middle sags by `sag` (down, -z), which bows towards the camera (band_front: by `bow`, and
    over the items it touches), and whose cross-section twists about its length by up to `twist_deg` at the
    middle. uv: u along the band, v across it, both in band widths (printed stripes keep their shape). Rendered as
    one thin sheet: the thin-dielectric BSDF models both faces of a slab this thin, so no second surface."""
    start, end = np.asarray(params["start"], dtype=np.float64), np.asarray(params["end"], dtype=np.float64)
    t = np.linspace(0.0, 1.0, BAND_SEGMENTS + 1)
    contacts = params.get("contacts") or []
    if contacts:   # a vertex at every kink of the taut string, so no straight segment cuts a corner it wraps
        chain = front_chain([tuple(start[:2]), tuple(end[:2]), *[tuple(c) for c in contacts]])
        t = np.unique(np.concatenate([t, np.clip((chain[:, 0] - start[0]) / (end[0] - start[0]), 0.0, 1.0)]))
    hump = 4 * t * (1 - t)                                   # 0 at the anchors, 1 at the middle
    centre = start + t[:, None] * (end - start)
    centre[:, 2] -= hump * params["sag"]
    centre[:, 1] = band_front(params, centre[:, 0])
    tangent = np.gradient(centre, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    up = np.array([0.0, 0.0, 1.0]) - tangent[:, 2:3] * tangent          # world up, made normal to the band's length
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    facing = np.cross(up, tangent)                                      # the sheet's normal
    angle = np.radians(params["twist_deg"]) * hump[:, None]
    across = np.cos(angle) * up + np.sin(angle) * facing                 # width direction, twisted about the tangent
    normal = np.cross(tangent, across)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    half = params["width"] / 2
    vertices = np.concatenate([centre - half * across, centre + half * across])
    n = len(t)
    k = np.arange(n - 1)
    faces = np.concatenate([np.stack([k, k + 1, n + k + 1], 1), np.stack([k, n + k + 1, n + k], 1)])
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(centre, axis=0), axis=1))]) / params["width"]
    uv = np.concatenate([np.c_[along, np.zeros(n)], np.c_[along, np.ones(n)]])
    return Part(name="band", vertices=vertices, faces=faces.astype(np.int64),
                normals=np.concatenate([normal, normal]).astype(np.float32), uv=uv)


def packaging_local(barrier: BarrierSpec, spec: SceneSpec, catalog) -> trimesh.Trimesh:
    """A packaging barrier's surface in its item's object coordinates."""
    item = next(o for o in spec.objects if o.instance_id == barrier.item_id)
    return package_mesh(barrier.kind, object_geometry(item, catalog).vertices, barrier.params)


def barrier_part(barrier: BarrierSpec, spec: SceneSpec, catalog) -> Part:
    """A barrier's surface in world coordinates: a band from its anchors, packaging or the item's own part where
    its item lies."""
    if barrier.kind == "elastic_band":
        return band_part(barrier.params)
    item = next(o for o in spec.objects if o.instance_id == barrier.item_id)
    if barrier.kind == "asset_part":
        part = object_geometry(item, catalog).parts[barrier.params["part"]]
        pose = np.asarray(item.pose, dtype=np.float64)
        return dataclasses.replace(part, vertices=apply(pose, part.vertices),
                                   normals=np.asarray(part.normals, dtype=np.float64) @ pose[:3, :3].T)
    mesh = packaging_local(barrier, spec, catalog)
    mesh.apply_transform(np.asarray(item.pose))
    return as_part(mesh, barrier.kind, smooth=barrier.kind != "card")
