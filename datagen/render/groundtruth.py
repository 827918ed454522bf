"""Ground truth by ray casting: one ray through each pixel centre, never averaged across edges."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.geometry.cameras import pixel_rays
from datagen.render.load import LoadedScene
from datagen.spec.models import CameraSpec
from datagen.spec.sample import GroundTruth


@dataclass(frozen=True)
class Hits:
    valid: np.ndarray      # (N,) bool
    points: np.ndarray     # (N, 3) float64 world
    normals: np.ndarray    # (N, 3) float64 world geometric normals
    shape: np.ndarray      # (N,) int index into scene.shapes(), -1 = none


JIT_ALIGNMENT = 64      # bytes: Dr.Jit emits aligned loads only from buffers aligned like its own


def _jit_floats(values: np.ndarray):
    """A JIT Float over float32 values in a 64-byte aligned buffer. Dr.Jit reads numpy memory in place and
    compiles its loads by the buffer's alignment, so numpy's arbitrary addresses would make each ray cast's
    kernel one of several, each compiled anew."""
    import mitsuba as mi

    buffer = np.empty(len(values) + JIT_ALIGNMENT // 4, dtype=np.float32)
    start = (-buffer.ctypes.data % JIT_ALIGNMENT) // 4
    aligned = buffer[start:start + len(values)]
    aligned[:] = values
    return mi.Float(aligned)


def intersect(scene, origin: np.ndarray, directions: np.ndarray) -> Hits:
    """First hits of rays from one origin (3,) or one origin per ray (N, 3); vectorised on JIT variants, a loop
    on scalar ones."""
    import drjit as dr
    import mitsuba as mi

    n = len(directions)
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    if not mi.variant().startswith("scalar"):
        o = np.broadcast_to(origin, (n, 3))
        ray = mi.Ray3f(mi.Point3f(*(_jit_floats(o[:, k]) for k in range(3))),
                       mi.Vector3f(*(_jit_floats(unit[:, k]) for k in range(3))))
        si = scene.ray_intersect(ray)
        valid = np.array(si.is_valid(), dtype=bool)
        points = np.stack([np.array(si.p[k], dtype=np.float64) for k in range(3)], -1)
        normals = np.stack([np.array(si.n[k], dtype=np.float64) for k in range(3)], -1)
        # a ShapePtr is a registry id on JIT backends; map it to the index in scene.shapes()
        registry = np.array(dr.reinterpret_array(mi.UInt32, scene.shapes_dr()), dtype=np.int64)
        lut = np.full(registry.max() + 2, -1, dtype=np.int64)
        lut[registry] = np.arange(len(registry))
        hit_ids = np.array(dr.reinterpret_array(mi.UInt32, si.shape), dtype=np.int64)
        shape = np.where(valid, lut[np.clip(hit_ids, 0, len(lut) - 1)], -1)
        return Hits(valid, points, normals, shape)
    by_name = {s.id(): k for k, s in enumerate(scene.shapes())}
    valid = np.zeros(n, dtype=bool)
    points = np.zeros((n, 3))
    normals = np.zeros((n, 3))
    shape = np.full(n, -1, dtype=np.int64)
    origins = np.broadcast_to(origin, (n, 3))
    for k in range(n):
        si = scene.ray_intersect(mi.Ray3f(mi.Point3f(*origins[k].tolist()), mi.Vector3f(*unit[k].tolist())))
        if si.is_valid():
            valid[k] = True
            points[k] = (si.p[0], si.p[1], si.p[2])
            normals[k] = (si.n[0], si.n[1], si.n[2])
            shape[k] = by_name[si.shape.id()]
    return Hits(valid, points, normals, shape)


MAX_CROSSINGS = 8           # surfaces of its own object a continued ray may pass before depth_back gives up
STEP_OFF = 1e-5             # m: continued rays start this far past the surface they left


def object_scene(loaded: LoadedScene, instance: int, shape_indices: np.ndarray):
    """A Mitsuba scene holding only one object's shapes (shared, not copied), built once per loaded scene: rays
    continued inside an object meet only its own surfaces, so a contact with the floor or a neighbour never
    hides its exit."""
    import mitsuba as mi

    if instance not in loaded.object_scenes:
        shapes = loaded.truth_scene.shapes()
        loaded.object_scenes[instance] = mi.load_dict({"type": "scene", **{f"part{k}": shapes[int(i)]
                                                                           for k, i in enumerate(shape_indices)}})
    return loaded.object_scenes[instance]


def exit_depth(loaded: LoadedScene, instance_of: np.ndarray, origin: np.ndarray, directions: np.ndarray,
               first: Hits, forward: np.ndarray) -> np.ndarray:
    """z where each ray leaves the object it first hit: continuing the ray against that object's own shapes
    only, the first crossing outward (geometric normal along the ray); crossings inward (a concave part met
    again) are passed. Rules where there is no such exit: a first hit seen from behind (the inside of an open
    scan), an open surface (the floor, a single sheet) or more than MAX_CROSSINGS crossings give
    depth_back = depth."""
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    n_shapes = len(loaded.truth_scene.shapes())
    back = np.where(first.valid, (first.points - origin) @ forward, 0.0)
    target = np.where(first.valid, instance_of[np.where(first.shape >= 0, first.shape, -1)], -1)
    entering = first.valid & (np.sum(first.normals * unit, axis=1) < 0)
    for instance in np.unique(target[entering & (target > 0)]):
        own = object_scene(loaded, int(instance), np.nonzero(instance_of[:n_shapes] == instance)[0])
        active = np.nonzero(entering & (target == instance))[0]
        points = first.points[active]
        for _ in range(MAX_CROSSINGS):
            if active.size == 0:
                break
            hits = intersect(own, points + STEP_OFF * unit[active], unit[active])
            leaving = hits.valid & (np.sum(hits.normals * unit[active], axis=1) > 0)
            back[active[leaving]] = (hits.points[leaving] - origin) @ forward
            keep = hits.valid & ~leaving
            active, points = active[keep], hits.points[keep]
    return back


def label_table(loaded: LoadedScene, scene) -> np.ndarray:
    """(instance, semantic, material) per shape index of `scene`, plus a last row of zeros for "no hit"."""
    shapes = scene.shapes()
    table = np.zeros((len(shapes) + 1, 3), dtype=np.int64)
    for k, s in enumerate(shapes):
        label = loaded.labels.get(s.id())
        if label is None:
            raise KeyError(f"shape {s.id()!r} has no ground-truth label")
        table[k] = (label.instance, label.semantic, label.material)
    return table


PACKAGING_TYPES = {"soft_wrap": 1, "hard_shell": 2, "card": 2}   # packaging.png: 0 none, 1 soft film, 2 hard plastic


def _packaging_type(barrier) -> int:
    if barrier.kind == "asset_part":      # an item's own plastic part (a blister's bubble), by its class
        return {4: 1, 5: 2}.get(barrier.material_class, 0)
    return PACKAGING_TYPES.get(barrier.kind, 0)


def first_surface(loaded: LoadedScene, origin, directions, forward, depth: np.ndarray):
    """(depth_first, barrier_mask, packaging) flat: the first surface of any kind, where it was an ignored barrier,
    and which packaging type it was (scenes with packaging; else None). Where no ignored barrier is hit first,
    the first surface is the `depth` surface itself, so depth_first takes depth's value there exactly."""
    hits = intersect(loaded.scene, origin, directions)
    table = label_table(loaded, loaded.scene)
    instance = table[np.where(hits.valid, hits.shape, len(table) - 1), 0]
    barriers = loaded.spec.barriers
    ignored = [b.instance_id for b in barriers if b.ignored]
    z = (hits.points - origin) @ forward
    # a ray grazing an edge can hit it in one scene's BVH and pass it in the other's: where `depth` found a nearer
    # surface than the barrier, that surface is the first one
    nearest = hits.valid & (z > 0) & ((depth == 0) | (z < depth))
    mask = nearest & np.isin(instance, ignored)
    packaging = None
    if loaded.spec.render.packaging_mask or any(b.kind in PACKAGING_TYPES for b in barriers):
        kind_of = {b.instance_id: _packaging_type(b) for b in barriers}
        lut = np.zeros(int(instance.max(initial=0)) + 1, dtype=np.uint8)
        for iid, t in kind_of.items():
            if iid < len(lut):
                lut[iid] = t
        packaging = np.where(hits.valid & (z > 0), lut[instance], 0).astype(np.uint8)
        packaging[(packaging == 1) & ~mask] = 0      # film counts where barrier_mask does (the same first surface)
    return np.where(mask, z, depth), mask, packaging


def _truth_surface(loaded: LoadedScene, origin, directions, forward):
    """The `depth` surface of each ray, from the scene less its ignored barriers: (hits, label table, valid,
    planar depth with 0 where nothing is hit, (instance, semantic, material) per ray)."""
    scene = loaded.truth_scene
    hits = intersect(scene, origin, directions)
    table = label_table(loaded, scene)
    labels = table[np.where(hits.valid, hits.shape, len(table) - 1)]
    z = (hits.points - origin) @ forward
    valid = hits.valid & (z > 0)
    return hits, table, valid, np.where(valid, z, 0.0), labels


def cast_pixels(loaded: LoadedScene, camera: CameraSpec, rows: np.ndarray, cols: np.ndarray) -> dict[str, np.ndarray]:
    """`depth`, `instance`, `semantic` and `material` of a view's chosen pixels (flat), cast exactly as `cast` casts
    them: the rays are taken from the whole view's grid, since a matrix product over fewer rows may round a
    direction differently, and a grazing ray could then hit another surface."""
    K = np.asarray(camera.K)
    w2c = np.asarray(camera.world_to_camera)
    origin, directions = pixel_rays(K, w2c, camera.width, camera.height)
    picked = directions[np.asarray(rows) * camera.width + np.asarray(cols)]
    _, _, valid, depth, labels = _truth_surface(loaded, origin, picked, w2c[2, :3])
    return {"depth": depth.astype(np.float32), "instance": np.where(valid, labels[:, 0], 0).astype(np.uint16),
            "semantic": np.where(valid, labels[:, 1], 0).astype(np.uint16),
            "material": np.where(valid, labels[:, 2], 0).astype(np.uint8)}


def cast(loaded: LoadedScene, camera: CameraSpec, depth_back: bool = False) -> GroundTruth:
    """Ground truth of one view: `depth` and the labels from the scene less its ignored barriers (docs/scene-format.md's
    policy), depth_first and barrier_mask from the full scene, disparity for stereo views."""
    H, W = camera.height, camera.width
    K = np.asarray(camera.K)
    w2c = np.asarray(camera.world_to_camera)
    origin, directions = pixel_rays(K, w2c, W, H)
    forward = w2c[2, :3]
    hits, table, valid, depth, labels = _truth_surface(loaded, origin, directions, forward)
    n_cam = hits.normals @ w2c[:3, :3].T
    n_cam /= np.maximum(np.linalg.norm(n_cam, axis=1, keepdims=True), 1e-12)
    p_cam = (hits.points - origin) @ w2c[:3, :3].T
    facing = np.sum(n_cam * p_cam, axis=1) > 0
    n_cam[facing] *= -1
    back = None
    if depth_back:
        instance_of = table[:, 0].copy()     # shape index -> instance; the last row (index -1) is "no hit"
        instance_of[-1] = -1
        back = exit_depth(loaded, instance_of, origin, directions, hits, forward)
        back = np.where(valid, np.maximum(back, depth), 0.0).astype(np.float32).reshape(H, W)
    first = mask = packaging = None
    if loaded.spec.barriers or loaded.spec.render.paired:
        first, mask, packaging = first_surface(loaded, origin, directions, forward, depth)
        first, mask = first.astype(np.float32).reshape(H, W), mask.astype(np.uint8).reshape(H, W)
        packaging = None if packaging is None else packaging.reshape(H, W)
    depth = depth.astype(np.float32).reshape(H, W)
    disparity = None
    if camera.baseline is not None:
        with np.errstate(divide="ignore"):
            disparity = np.where(depth > 0, K[0, 0] * camera.baseline / depth.astype(np.float64), 0.0).astype(np.float32)
    return GroundTruth(
        depth_back=back, depth_first=first, barrier_mask=mask, disparity=disparity, packaging=packaging,
        depth=depth,
        instance=np.where(valid, labels[:, 0], 0).astype(np.uint16).reshape(H, W),
        semantic=np.where(valid, labels[:, 1], 0).astype(np.uint16).reshape(H, W),
        material=np.where(valid, labels[:, 2], 0).astype(np.uint8).reshape(H, W),
        normal=np.where(valid[:, None], n_cam, 0.0).astype(np.float32).reshape(H, W, 3),
    )
