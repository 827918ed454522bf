"""settle(spec) -> spec with resting poses: a PyBullet drop on its own DIRECT client, fixed step, deterministic."""
from __future__ import annotations

import ctypes
import hashlib
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p
import trimesh

from datagen import durable
from datagen.assets import Catalog, cache_dir
from datagen.assets.collision import reduced_hull
from datagen.geometry.band_drape import drape_bands
from datagen.geometry.barriers import PACKAGING_KINDS, barrier_part, packaging_local
from datagen.geometry.objects import ObjectGeometry, object_geometry, primitive_geometry
from datagen.geometry.transforms import apply, matrix_to_quat, quat_to_matrix, rigid
from datagen.recipe.models import PhysicsCfg
from datagen.spec.models import PhysicsRecord, SceneSpec, matrix


class SceneRejected(RuntimeError):
    """The sampled layout cannot be used (still moving, left the tote, ...): retry with another sub-seed."""


@dataclass(frozen=True)
class Collider:
    """A dynamic item as PyBullet sees it: convex pieces in its principal frame at the centre of mass, so the
    inertia tensor is diagonal and exact (not PyBullet's box guess)."""

    hulls: tuple[np.ndarray, ...]   # each (N, 3), in object coordinates
    com: np.ndarray                 # (3,) centre of mass in object coordinates
    axes: np.ndarray                # (3, 3) columns = principal axes in object coordinates
    inertia: np.ndarray             # (3,) principal moments
    mass: float
    sphere_radius: float | None

    @property
    def body_to_object(self) -> np.ndarray:
        return rigid(self.axes, self.com)

    @property
    def hull_vertices(self) -> np.ndarray:
        return np.vstack(self.hulls)


def collider(geo: ObjectGeometry) -> Collider:
    m = geo.mass
    axes = np.eye(3) if geo.sphere_radius is not None else np.asarray(m.axes)
    return Collider(tuple(geo.hulls), np.asarray(m.com), axes, np.asarray(m.inertia), float(m.mass), geo.sphere_radius)


def packaged(c: Collider, obj, spec: SceneSpec, catalog: Catalog) -> Collider:
    """A wrapped item collides as its packaging (film or shell and card, the outermost surface), with the item's
    own mass: the package lies on the table and the item rests inside it."""
    wraps = [packaging_local(b, spec, catalog) for b in spec.barriers
             if b.item_id == obj.instance_id and b.kind in PACKAGING_KINDS]
    if not wraps:
        return c
    hulls = tuple(reduced_hull(trimesh.convex.convex_hull(w.vertices).vertices) for w in wraps)
    return Collider(hulls, c.com, c.axes, c.inertia, c.mass, None)


def _collision_shape(c: Collider, client: int) -> int:
    if c.sphere_radius is not None:
        return p.createCollisionShape(p.GEOM_SPHERE, radius=c.sphere_radius, physicsClientId=client)
    to_body = np.linalg.inv(c.body_to_object)
    pieces = [apply(to_body, h) for h in c.hulls]
    if len(pieces) == 1:
        return _mesh_shape(pieces[0], client)
    # PyBullet takes a compound of convex pieces only from a file: one OBJ object per hull
    return p.createCollisionShape(p.GEOM_MESH, fileName=str(_hulls_obj(pieces)), physicsClientId=client)


def _mesh_shape(vertices: np.ndarray, client: int) -> int:
    """A convex mesh shape from its (N, 3) vertices. PyBullet's createCollisionShape (3.2.7) takes references to
    the vertex list and to each row that it never gives back, so every shape leaked its lists and floats (~150 B a
    vertex, ~3 MB per 100 smoke scenes in a worker). The references the call added are released here, measured by
    refcount (none, should a later PyBullet fix the leak), so our lists are freed as usual."""
    rows = vertices.tolist()
    objects = [rows, *rows]
    before = [sys.getrefcount(o) for o in objects]
    shape = p.createCollisionShape(p.GEOM_MESH, vertices=rows, physicsClientId=client)
    for o, count in zip(objects, before):
        for _ in range(sys.getrefcount(o) - count):
            ctypes.pythonapi.Py_DecRef(ctypes.py_object(o))
    return shape


def _hulls_obj(pieces: list[np.ndarray]) -> Path:
    """An OBJ file with one object per convex piece, cached by content (same item and scale: same file)."""
    h = hashlib.sha256()
    for piece in pieces:
        h.update(np.ascontiguousarray(piece, dtype=np.float64).tobytes() + b"|")
    path = cache_dir() / "pybullet" / f"{h.hexdigest()[:24]}.obj"
    if path.is_file():
        return path
    lines, base = [], 1
    for k, piece in enumerate(pieces):
        hull = trimesh.convex.convex_hull(piece)
        lines.append(f"o hull{k}")
        lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in hull.vertices]
        lines += [f"f {a + base} {b + base} {c + base}" for a, b, c in hull.faces]
        base += len(hull.vertices)
    path.parent.mkdir(parents=True, exist_ok=True)
    durable.write_text(path, "\n".join(lines) + "\n")
    return path


def direct_client() -> int:
    """A DIRECT client that reads mesh files afresh: PyBullet's file cache is process-wide and outlives its clients,
    so every compound hull file (one per item and scale, _hulls_obj) would stay in a worker's memory for good."""
    client = p.connect(p.DIRECT)
    p.setPhysicsEngineParameter(enableFileCaching=0, physicsClientId=client)
    return client


def build_world(spec: SceneSpec, catalog: Catalog, client: int) -> dict[int, tuple[int, Collider]]:
    """Floor, containers (static boxes) and items (dynamic hulls) at their spec poses; item id -> (body, collider)."""
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    p.createMultiBody(0, plane, basePosition=(0, 0, spec.floor.height), physicsClientId=client)
    for obj in spec.objects:
        if obj.role != "container":
            continue
        pose = np.asarray(obj.pose)
        for box in primitive_geometry(obj.primitive).boxes:
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=box.half, physicsClientId=client)
            p.createMultiBody(0, shape, basePosition=apply(pose, np.array([box.centre]))[0].tolist(),
                              baseOrientation=matrix_to_quat(pose[:3, :3]).tolist(), physicsClientId=client)
    for container in spec.containers:
        _front_plate(container, front_plane(spec, container.container_id), client)
    bodies = {}
    for obj in spec.items():
        c = packaged(collider(object_geometry(obj, catalog)), obj, spec, catalog)
        pose = np.asarray(obj.pose)
        body_pose = pose @ c.body_to_object
        body = p.createMultiBody(c.mass, _collision_shape(c, client), basePosition=body_pose[:3, 3].tolist(),
                                 baseOrientation=matrix_to_quat(body_pose[:3, :3]).tolist(), physicsClientId=client)
        p.changeDynamics(body, -1, localInertiaDiagonal=c.inertia.tolist(), physicsClientId=client)
        bodies[obj.instance_id] = (body, c)
    return bodies


REST_HOLD = 0.25        # s every item must stay at rest before a scene counts as settled
REST_SECONDS = 0.25     # s re-simulated after reloading settled poses (as datagen verify does)
RELOAD_MOVE_MAX = 0.002  # m an item may move then (verify allows 5 mm)
RELOAD_ROUNDS = 3       # reloads before a scene whose stacks keep shifting is rejected
FRONT_PLATE = 0.02      # m thick collision-only plate over a compartment's opening while items settle


def front_plane(spec: SceneSpec, container_id: int) -> float:
    """y of what holds a shelf compartment's items in at the front: its elastic bands' plane when it has bands
    (items stocked up to them touch them), else its opening."""
    container = next(c for c in spec.containers if c.container_id == container_id)
    bands = [b.params["start"][1] for b in spec.barriers if b.kind == "elastic_band" and b.container_id == container_id]
    return float(min([container.lo[1], *bands]))


def _front_plate(container, front: float, client: int) -> None:
    """Close a shelf compartment's open front at `front` for physics only (its bands hold items in the real
    thing), so nothing settles protruding through it."""
    lo, hi = np.asarray(container.lo), np.asarray(container.hi)
    half = [(hi[0] - lo[0]) / 2, FRONT_PLATE / 2, (hi[2] - lo[2]) / 2]
    centre = [(hi[0] + lo[0]) / 2, front - FRONT_PLATE / 2, (hi[2] + lo[2]) / 2]
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    p.createMultiBody(0, shape, basePosition=centre, physicsClientId=client)


def set_friction(bodies, friction: float, rolling_friction: float, client: int) -> None:
    for body, _ in bodies.values():
        p.changeDynamics(body, -1, lateralFriction=friction, rollingFriction=rolling_friction,
                         spinningFriction=rolling_friction, physicsClientId=client)


def body_pose(body: int, c: Collider, client: int) -> np.ndarray:
    """Mesh-to-world pose of a body (PyBullet reports the body frame: principal axes at the centre of mass)."""
    pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=client)
    return rigid(quat_to_matrix(quat), pos) @ np.linalg.inv(c.body_to_object)


def _drop(spec: SceneSpec, cfg: PhysicsCfg, catalog: Catalog, watch_tote: bool) -> tuple[dict, int, float]:
    """Step a fresh world built from the spec's poses until every item has stayed at rest for REST_HOLD.

    Returns the final poses, the steps taken and how far (m) the farthest item had moved after REST_SECONDS,
    which is what `datagen verify` measures when it reloads a scene."""
    client = direct_client()
    try:
        p.setPhysicsEngineParameter(fixedTimeStep=cfg.time_step, deterministicOverlappingPairs=1, physicsClientId=client)
        bodies = build_world(spec, catalog, client)
        set_friction(bodies, cfg.friction, cfg.rolling_friction, client)
        start = {iid: body_pose(body, c, client)[:3, 3].copy() for iid, (body, c) in bodies.items()}
        min_steps = int(REST_SECONDS / cfg.time_step)   # items start at rest in the air: do not call that settled
        watch = _tote_watch(spec) if watch_tote and cfg.require_inside and not spec.containers else None
        settled, step, still_since, early = False, 0, None, 0.0
        while step < cfg.max_steps:
            p.stepSimulation(physicsClientId=client)
            step += 1
            if step == min_steps:
                early = max(float(np.linalg.norm(body_pose(b, c, client)[:3, 3] - start[iid]))
                            for iid, (b, c) in bodies.items())
            if step % cfg.check_every:
                continue
            if watch is not None:
                gone = watch(bodies, client)
                if gone:   # the end check would fail: stop now (rejected attempts were half of all physics time)
                    raise SceneRejected(f"items {gone} fell out of the tote")
            if step >= min_steps and _at_rest(bodies, cfg, client):
                # at rest for REST_HOLD, not for one check: a book balanced on its edge or an item at the top of
                # a topple is still for a moment, then falls
                still_since = step if still_since is None else still_since
                if (step - still_since) * cfg.time_step >= REST_HOLD:
                    settled = True
                    break
            else:
                still_since = None
        if not settled:
            raise SceneRejected(f"items still moving after {cfg.max_steps} steps")
        return {iid: body_pose(body, c, client) for iid, (body, c) in bodies.items()}, step, early
    finally:
        p.disconnect(client)


def _posed(spec: SceneSpec, poses: dict) -> SceneSpec:
    objects = tuple(o.model_copy(update={"pose": matrix(poses[o.instance_id])}) if o.instance_id in poses else o
                    for o in spec.objects)
    return spec.model_copy(update={"objects": objects})


def settle(spec: SceneSpec, cfg: PhysicsCfg, catalog: Catalog) -> SceneSpec:
    """Drop the items until every one is at rest; reject a scene whose items keep moving, leave the tote or (when
    they need not be in one) roll away.

    Then reload the settled poses into a fresh world, as `datagen verify` does: a crowded stack that was at rest
    only thanks to the solver's remembered contacts (leaning items, a book on edge) moves then; it settles again
    from there, for at most RELOAD_ROUNDS reloads, until a reload leaves everything within RELOAD_MOVE_MAX."""
    poses, step, _ = _drop(spec, cfg, catalog, watch_tote=True)
    for _ in range(RELOAD_ROUNDS):
        again, steps, early = _drop(_posed(spec, poses), cfg, catalog, watch_tote=False)
        step += steps
        if early <= RELOAD_MOVE_MAX:
            break
        poses = again
    else:
        raise SceneRejected(f"items keep moving when their settled poses are reloaded ({RELOAD_ROUNDS} tries)")
    # packaging objects follow the item they wrap
    moved = {o.instance_id: poses[o.item_id] for o in spec.objects if o.role == "packaging" and o.item_id in poses}
    poses.update(moved)
    objects = tuple(o.model_copy(update={"pose": matrix(poses[o.instance_id])}) if o.instance_id in poses else o
                    for o in spec.objects)
    objects = lift_packages(spec.model_copy(update={"objects": objects}), catalog)
    barriers = drape_bands(spec.barriers, objects, catalog)     # bands wrap the items where they came to rest
    settled_spec = spec.model_copy(update={"objects": objects, "barriers": barriers, "physics": PhysicsRecord(
        steps=step, settled=True, require_inside=cfg.require_inside, time_step=cfg.time_step, friction=cfg.friction,
        rolling_friction=cfg.rolling_friction)})
    if cfg.require_inside and any(o.role == "container" for o in spec.objects):
        outside = items_outside(settled_spec, catalog, cfg.containment_tolerance)
        if outside:
            raise SceneRejected(f"items {outside} ended outside their {'compartment' if spec.containers else 'tote'}")
    else:
        strays = scattered(settled_spec, catalog, cfg.scatter_limit)
        if strays:
            raise SceneRejected(f"items {strays} rolled more than {cfg.scatter_limit} m from the centre")
    return settled_spec


LIFT_CLEARANCE = 1e-4      # m a lifted package keeps above the surface it rests on


def lift_packages(spec: SceneSpec, catalog: Catalog) -> tuple:
    """Objects with each packaged item (and its packaging objects) raised out of the static surface beneath it:
    Bullet lets resting contacts sink a fraction of a millimetre, but a film or shell must not enter the table."""
    lifts = {}
    for item in spec.items():
        wraps = [b for b in spec.barriers if b.item_id == item.instance_id and b.kind in PACKAGING_KINDS]
        if not wraps:
            continue
        points = np.vstack([barrier_part(b, spec, catalog).vertices for b in wraps])
        low = points[np.argmin(points[:, 2])]
        tops = [centre[2] + half[2] for o in spec.objects if o.role == "container" and o.primitive.boxes
                for centre, half in o.primitive.boxes
                if abs(low[0] - centre[0]) <= half[0] and abs(low[1] - centre[1]) <= half[1] and centre[2] + half[2] <= low[2] + 0.005]
        if tops and max(tops) + LIFT_CLEARANCE > low[2]:
            lifts[item.instance_id] = max(tops) + LIFT_CLEARANCE - low[2]
    out = []
    for o in spec.objects:
        dz = lifts.get(o.instance_id if o.role == "item" else o.item_id, 0.0)
        pose = np.asarray(o.pose).copy()
        pose[2, 3] += dz
        out.append(o.model_copy(update={"pose": matrix(pose)}) if dz else o)
    return tuple(out)


def _tote_watch(spec: SceneSpec):
    """A check, for scenes whose items must end in the tote, that names the items already beside it: centre of
    mass beyond the outer walls and below the rim. To get back in such an item would have to climb over a wall,
    so the check after settling would reject the scene anyway; finding it early saves simulating the rest."""
    tote = next((o for o in spec.objects if o.role == "container"), None)
    if tote is None or tote.primitive is None or tote.primitive.type != "tote":
        return None
    to_tote = np.linalg.inv(np.asarray(tote.pose))
    half = np.asarray(tote.primitive.inner_size[:2]) / 2 + tote.primitive.wall_thickness
    rim = tote.primitive.inner_size[2]

    def beside(bodies, client: int) -> list[int]:
        gone = []
        for iid, (body, _) in bodies.items():
            com = apply(to_tote, np.array([p.getBasePositionAndOrientation(body, physicsClientId=client)[0]]))[0]
            if com[2] < rim and (np.abs(com[:2]) > half).any():
                gone.append(iid)
        return gone

    return beside


def _at_rest(bodies, cfg: PhysicsCfg, client: int) -> bool:
    for body, _ in bodies.values():
        lin, ang = p.getBaseVelocity(body, physicsClientId=client)
        if np.linalg.norm(lin) > cfg.linear_threshold or np.linalg.norm(ang) > cfg.angular_threshold:
            return False
    return True


def outside_container(spec: SceneSpec, catalog: Catalog, tolerance: float) -> list[int]:
    """Items whose hull leaves the tote's inner footprint, sinks below its floor, or whose centre of mass is above
    the rim (an item may stick out of a full tote, but must rest in it)."""
    tote = next(o for o in spec.objects if o.role == "container")
    inner = np.asarray(tote.primitive.inner_size)
    to_tote = np.linalg.inv(np.asarray(tote.pose))
    bad = []
    for obj in spec.items():
        c = collider(object_geometry(obj, catalog))
        local = apply(to_tote @ np.asarray(obj.pose), c.hull_vertices)
        com = apply(to_tote @ np.asarray(obj.pose), c.com[None])[0]
        if c.sphere_radius is not None:
            lo, hi = com - c.sphere_radius, com + c.sphere_radius
        else:
            lo, hi = local.min(axis=0), local.max(axis=0)
        inside = (np.all(np.abs(lo[:2]) <= inner[:2] / 2 + tolerance) and np.all(np.abs(hi[:2]) <= inner[:2] / 2 + tolerance)
                  and lo[2] >= -tolerance and com[2] <= inner[2])
        if not inside:
            bad.append(obj.instance_id)
    return bad


def items_outside(spec: SceneSpec, catalog: Catalog, tolerance: float) -> list[int]:
    """Items outside what holds them: their shelf compartment in shelf scenes, else the tote."""
    if spec.containers:
        return outside_compartment(spec, catalog, tolerance)
    return outside_container(spec, catalog, tolerance)


def outside_compartment(spec: SceneSpec, catalog: Catalog, tolerance: float) -> list[int]:
    """Items of a shelf scene whose hull reaches outside their compartment's free space (up to the plane that
    holds them at the front: its bands, else its opening)."""
    boxes = {}
    for c in spec.containers:          # the front bound is the plane that held the items in (front_plane)
        lo = np.asarray(c.lo, dtype=np.float64).copy()
        lo[1] = front_plane(spec, c.container_id)
        boxes[c.container_id] = (lo - tolerance, np.asarray(c.hi) + tolerance)
    bad = []
    for obj in spec.items():
        lo, hi = boxes[obj.container_id]
        c = collider(object_geometry(obj, catalog))
        if c.sphere_radius is not None:
            centre = np.asarray(obj.pose)[:3, 3]
            pts = np.array([centre - c.sphere_radius, centre + c.sphere_radius])
        else:
            pts = apply(np.asarray(obj.pose), c.hull_vertices)
        if (pts < lo).any() or (pts > hi).any():
            bad.append(obj.instance_id)
    return bad


def scattered(spec: SceneSpec, catalog: Catalog, limit: float) -> list[int]:
    """Items whose centre of mass ended more than `limit` from the vertical axis through the scene's centre."""
    bad = []
    for obj in spec.items():
        com = apply(np.asarray(obj.pose), collider(object_geometry(obj, catalog)).com[None])[0]
        if np.hypot(com[0], com[1]) > limit:
            bad.append(obj.instance_id)
    return bad


def max_penetration(spec: SceneSpec, catalog: Catalog) -> float:
    """Deepest overlap (m, >= 0) between any two bodies of a settled scene, from PyBullet's closest points."""
    client = direct_client()
    try:
        bodies = build_world(spec, catalog, client)
        p.performCollisionDetection(physicsClientId=client)
        deepest = 0.0
        for body, _ in bodies.values():
            for contact in p.getContactPoints(bodyA=body, physicsClientId=client):
                deepest = max(deepest, -contact[8])
        return deepest
    finally:
        p.disconnect(client)
