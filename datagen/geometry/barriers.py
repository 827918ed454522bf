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


def band_part(params: dict) -> Part:
    """An elastic band stretched from `start` to `end` (world, its anchors at the container's sides): a ribbon
    `width` tall whose middle sags by `sag` (down, -z) and bows by `bow` (towards the camera, -y), and whose
    cross-section twists about its length by up to `twist_deg` at the middle. Rendered as one thin sheet: the
    soft-plastic thin-dielectric BSDF models both faces of a slab this thin, so no second surface is needed."""
    start, end = np.asarray(params["start"], dtype=np.float64), np.asarray(params["end"], dtype=np.float64)
    t = np.linspace(0.0, 1.0, BAND_SEGMENTS + 1)
    hump = 4 * t * (1 - t)                                   # 0 at the anchors, 1 at the middle
    centre = start + t[:, None] * (end - start)
    centre -= np.outer(hump * params["sag"], [0.0, 0.0, 1.0]) + np.outer(hump * params["bow"], [0.0, 1.0, 0.0])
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
    n = BAND_SEGMENTS + 1
    k = np.arange(BAND_SEGMENTS)
    faces = np.concatenate([np.stack([k, k + 1, n + k + 1], 1), np.stack([k, n + k + 1, n + k], 1)])
    return Part(name="band", vertices=vertices, faces=faces.astype(np.int64),
                normals=np.concatenate([normal, normal]).astype(np.float32))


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
