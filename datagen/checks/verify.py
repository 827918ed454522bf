"""`datagen verify DIR`: check every scene directory against its own scene.json, geometry and physics.

Each check returns findings (scene, view, check, message); no findings means the scene passed. The checks:
files and dtypes, camera.json vs scene.json, depth (finite, >= 0, in range), normals, depth_back and
object_depth, depth vs depth_first vs barrier_mask, ids in the masks vs scene.json, stereo disparity and
left/right consistency, cross-view reprojection, instance ids across views, with/without-barrier RGB outside the
barrier, a sample of pixels re-cast against the scene rebuilt from scene.json, objects at rest (re-simulated
from the recorded poses) inside their container when the scene required it, and, when asked, render meshes that
do not interpenetrate (geometry/overlap.py).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from datagen.checks.covisible import Covisible, covisible
from datagen.checks.crossview import crossview_problems, id_agreement
from datagen.checks.recast import recast_problems, sample_pixels
from datagen.geometry.cameras import invert_rigid
from datagen.geometry.overlap import FLOOR_ID, MAX_PENETRATION, render_overlaps
from datagen.physics.settle import body_pose, build_world, direct_client, items_outside, set_friction
from datagen.recipe.validation import first_error
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import complete_scenes
from datagen.spec.models import PhysicsRecord, SceneSpec

DEPTH_RANGE = (0.01, 50.0)          # m: any valid depth outside this is a bug, not a scene
LABEL_AGREE = 0.999                 # share of an instance's pixels whose semantic id matches scene.json
FIXED_PART_CLASSES = {3, 4, 5}      # a part may carry its own class (a blister's bubble is hard plastic)
MV_MEDIAN_MAX = 1e-3                # m, cross-view reprojection, like gtcheck
DISP_TOL = 1e-3                     # px
REST_SECONDS = 0.25                 # re-simulated after loading the recorded poses
REST_MOVE_MAX = 0.005               # m an item may move in that time
BARRIER_OUTSIDE_MAX = 2.0           # median |rgb - rgb_nobarrier| (8-bit) allowed outside the barrier and packaging
                                    # masks (a same-seed pair; the mean also carries the barrier's shadows)


@dataclass(frozen=True)
class Finding:
    scene: str
    view: str | None
    check: str
    message: str

    def __str__(self) -> str:
        where = f"{self.scene}/{self.view}" if self.view else self.scene
        return f"FAIL {where} {self.check}: {self.message}"


class _Scene:
    """Files of one scene, read lazily, with every finding collected."""

    def __init__(self, path: Path):
        self.path = path
        self.name = path.name
        self.findings: list[Finding] = []
        self.spec: SceneSpec | None = None
        self.views: dict[str, dict] = {}
        self._pairs: dict[tuple[str, str], Covisible] = {}

    def pairs(self, vi: str, vj: str) -> Covisible:
        """View vi's pixels in view vj (covisible.py), made once for the depth and the id checks across views."""
        if (vi, vj) not in self._pairs:
            self._pairs[(vi, vj)] = covisible(self.views[vi], self.views[vj])
        return self._pairs[(vi, vj)]

    def fail(self, view, check, message):
        self.findings.append(Finding(self.name, view, check, message))

    def read(self, view: str, name: str, kind: str, channels=("Z",)):
        path = self.path / view / name
        if not path.is_file():
            self.fail(view, "files", f"{name} is missing")
            return None
        try:
            if kind == "exr":
                data = read_exr(path)
                missing = [c for c in channels if c not in data]
                if missing:
                    self.fail(view, "files", f"{name} lacks channel(s) {missing}")
                    return None
                out = np.stack([data[c] for c in channels], -1) if len(channels) > 1 else data[channels[0]]
                if out.dtype != np.float32:
                    self.fail(view, "files", f"{name} is {out.dtype}, expected float32")
                return out
            return read_png(path)
        except Exception as e:   # noqa: BLE001 - an unreadable file is a finding, not a crash
            self.fail(view, "files", f"{name} cannot be read: {e}")
            return None


def _load(scene: _Scene) -> bool:
    try:
        scene.spec = SceneSpec.from_json((scene.path / schema.SCENE_JSON).read_text())
    except ValidationError as e:      # names the key (pydantic's own first line is "1 validation error for ...")
        scene.fail(None, schema.SCENE_JSON, f"does not validate: {first_error(e, SceneSpec)}")
        return False
    except ValueError as e:
        scene.fail(None, schema.SCENE_JSON, f"does not validate: {str(e).splitlines()[0]}")
        return False
    spec = scene.spec
    for camera in spec.cameras:
        v = camera.name
        cam_path = scene.path / v / schema.CAMERA_JSON
        if not cam_path.is_file():
            scene.fail(v, "files", "camera.json is missing")
            continue
        cam = json.loads(cam_path.read_text())
        if not np.allclose(cam["K"], camera.K) or not np.allclose(cam["world_to_camera"], camera.world_to_camera):
            scene.fail(v, "camera", "camera.json K / world_to_camera differ from scene.json")
        w2c = np.asarray(camera.world_to_camera)
        if np.abs(w2c[:3, :3] @ w2c[:3, :3].T - np.eye(3)).max() > 1e-5 or abs(np.linalg.det(w2c[:3, :3]) - 1) > 1e-5:
            scene.fail(v, "camera", "world_to_camera is not a rigid rotation")
        data = {"camera": cam, "K": np.asarray(camera.K), "w2c": w2c,
                "rgb": scene.read(v, schema.RGB, "png"), "depth": scene.read(v, schema.DEPTH, "exr"),
                "normal": scene.read(v, schema.NORMAL, "exr", schema.NORMAL_CHANNELS),
                "instance": scene.read(v, schema.INSTANCE, "png"), "semantic": scene.read(v, schema.SEMANTIC, "png"),
                "material": scene.read(v, schema.MATERIAL, "png")}
        if spec.render.depth_back:
            data["depth_back"] = scene.read(v, schema.DEPTH_BACK, "exr")
            data["object_depth"] = scene.read(v, schema.OBJECT_DEPTH, "exr")
        if spec.sensor is not None:
            data["depth_sensor"] = scene.read(v, schema.DEPTH_SENSOR, "exr")
        if spec.barriers or spec.render.paired:
            data["depth_first"] = scene.read(v, schema.DEPTH_FIRST, "exr")
            data["barrier_mask"] = scene.read(v, schema.BARRIER_MASK, "png")
            data["rgb_nobarrier"] = scene.read(v, schema.RGB_NOBARRIER, "png")
        if (scene.path / v / schema.PACKAGING).is_file():
            data["packaging"] = scene.read(v, schema.PACKAGING, "png")
        if (scene.path / v / schema.DISPARITY).is_file():
            data["disparity"] = scene.read(v, schema.DISPARITY, "exr", (schema.DISPARITY_CHANNEL,))
        expected = {"rgb": (np.uint8, 3), "instance": (np.uint16, 2), "semantic": (np.uint16, 2),
                    "material": (np.uint8, 2), "barrier_mask": (np.uint8, 2), "rgb_nobarrier": (np.uint8, 3)}
        for key, value in data.items():
            if not isinstance(value, np.ndarray) or key in ("K", "w2c"):
                continue
            if value.shape[:2] != (camera.height, camera.width):
                scene.fail(v, "files", f"{key} is {value.shape[1]}x{value.shape[0]}, camera is {camera.width}x{camera.height}")
                data[key] = None
            elif key in expected and (value.dtype != expected[key][0] or value.ndim != expected[key][1]):
                scene.fail(v, "files", f"{key} is {value.dtype} with {value.ndim} dims, expected {expected[key][0].__name__}")
        scene.views[v] = data
    return True


def check_depth(scene: _Scene) -> None:
    for v, d in scene.views.items():
        depth = d["depth"]
        if depth is None:
            continue
        bad = ~np.isfinite(depth)
        if bad.any():
            scene.fail(v, "depth", f"{int(bad.sum())} non-finite values in depth.exr")
        neg = np.isfinite(depth) & (depth < 0)
        if neg.any():
            scene.fail(v, "depth", f"{int(neg.sum())} negative values in depth.exr")
        valid = np.isfinite(depth) & (depth > 0)
        out = valid & ((depth < DEPTH_RANGE[0]) | (depth > DEPTH_RANGE[1]))
        if out.any():
            scene.fail(v, "depth", f"{int(out.sum())} valid depths outside {DEPTH_RANGE} m")
        if d["normal"] is not None:
            norm = np.linalg.norm(d["normal"], axis=-1)
            if np.abs(norm[valid] - 1).max(initial=0) > 1e-3 or np.abs(norm[~valid]).max(initial=0) > 0:
                scene.fail(v, "normal", "normals are not unit where depth is valid or not 0 where it is not")
        if d["instance"] is not None and (d["instance"][~valid] != 0).any():
            scene.fail(v, "ids", "instance ids where depth is invalid")
        back, thick = d.get("depth_back"), d.get("object_depth")
        if back is not None:
            if (back[valid] < depth[valid] - 1e-6).any() or (back[~valid] != 0).any():
                scene.fail(v, "depth_back", "depth_back is nearer than depth, or non-zero where depth is 0")
            if thick is not None and np.abs(thick - (back - depth)).max() > 1e-6:
                scene.fail(v, "depth_back", "object_depth != depth_back - depth")
        first, mask = d.get("depth_first"), d.get("barrier_mask")
        if first is not None and mask is not None:
            inside = mask > 0
            if (np.abs(first - depth)[~inside & valid] > 1e-6).any():
                scene.fail(v, "barrier", "depth_first differs from depth outside barrier_mask")
            behind = inside & valid      # inside the mask depth may be 0: nothing behind the barrier
            if (first[behind] > depth[behind] + 1e-6).any():
                scene.fail(v, "barrier", "depth_first is behind depth inside barrier_mask")
            if (first[inside] <= 0).any():
                scene.fail(v, "barrier", "depth_first is 0 inside barrier_mask")


def check_ids(scene: _Scene) -> None:
    spec = scene.spec
    objects = {o.instance_id: o for o in spec.objects}
    for b in spec.barriers:
        objects.setdefault(b.instance_id, None)
    for v, d in scene.views.items():
        inst, sem, mat = d["instance"], d["semantic"], d["material"]
        if inst is None:
            continue
        unknown = sorted(set(np.unique(inst).tolist()) - {0} - set(objects))
        if unknown:
            scene.fail(v, "ids", f"instance ids {unknown[:10]} in instance.png are not in scene.json")
        if mat is not None and mat.max(initial=0) > 5:
            scene.fail(v, "ids", f"material values up to {int(mat.max())}, expected 0..5")
        for iid, obj in objects.items():
            if obj is None:
                continue
            sel = inst == iid
            if not sel.any():
                continue
            if sem is not None and (sem[sel] == obj.semantic_id).mean() < LABEL_AGREE:
                scene.fail(v, "ids", f"instance {iid}: semantic ids disagree with scene.json ({obj.semantic_id})")
            allowed = {obj.material_class} | FIXED_PART_CLASSES
            if mat is not None and np.isin(mat[sel], list(allowed)).mean() < LABEL_AGREE:
                scene.fail(v, "ids", f"instance {iid}: material classes disagree with scene.json ({obj.material_class})")


def reprojection_errors(di, dj, max_points: int = 40000, with_ids: bool = False, pairs: Covisible | None = None):
    """|dz| of view i's surface points in view j where j sees the same surface (covisible.py); with with_ids also
    the instance id of each point. `pairs`: the correspondences, when already made."""
    pairs = covisible(di, dj, max_points) if pairs is None else pairs
    errors = np.abs(pairs.zj - pairs.z)[pairs.same]
    if not with_ids:
        return errors
    ids = di["instance"][pairs.v, pairs.u] if di["instance"] is not None else np.zeros(len(pairs.v), np.uint16)
    return errors, ids[pairs.same]


def check_multiview(scene: _Scene) -> None:
    views = [(v, d) for v, d in scene.views.items() if d["depth"] is not None]
    if len(views) < 2:
        return
    for vi, di in views:
        for vj, dj in views:
            if vi == vj:
                continue
            errors, ids = reprojection_errors(di, dj, with_ids=True, pairs=scene.pairs(vi, vj))
            if len(errors) >= 200 and np.median(errors) > MV_MEDIAN_MAX:
                scene.fail(vi, "multiview", f"into {vj}: median reprojection |dz| {np.median(errors):.4f} m over "
                                            f"{len(errors)} co-visible pixels (> {MV_MEDIAN_MAX} m)")
                continue
            # per object too: a camera sliding parallel to the floor leaves the floor's depth unchanged
            for iid in np.unique(ids):
                own = errors[ids == iid]
                if iid > 0 and len(own) >= 200 and np.median(own) > MV_MEDIAN_MAX:
                    scene.fail(vi, "multiview", f"into {vj}: instance {int(iid)} median reprojection |dz| "
                                                f"{np.median(own):.4f} m over {len(own)} pixels (> {MV_MEDIAN_MAX} m)")
                    break


def check_crossview(scene: _Scene) -> None:
    """Every ordered pair of views (stereo pairs, multi-view sets): instance ids agree where both see a surface."""
    views = [(v, d) for v, d in scene.views.items() if d["depth"] is not None and d["instance"] is not None]
    for vi, di in views:
        for vj, dj in views:
            if vi != vj:
                agreement = id_agreement(scene.pairs(vi, vj), di["instance"], dj["instance"], dj["depth"])
                for message in crossview_problems(vj, agreement):
                    scene.fail(vi, "crossview", message)


def check_recast(scene: _Scene, recaster) -> None:
    """A seeded sample of every view's pixels cast again against the scene rebuilt from scene.json (recast.py);
    `recaster`: spec -> (view index, rows, cols) -> cast values, from render/recast.py via the caller."""
    spec = scene.spec
    try:
        cast_view = recaster(spec)
    except Exception as e:   # noqa: BLE001 - e.g. an asset missing from this machine's library
        scene.fail(None, "recast", f"cannot rebuild the scene: {type(e).__name__}: {e}")
        return
    for k, camera in enumerate(spec.cameras):
        written = scene.views.get(camera.name)
        if written is None:
            continue
        rows, cols = sample_pixels(written["instance"], camera.height, camera.width, spec.scene_index, k)
        for message in recast_problems(written, cast_view(k, rows, cols), rows, cols):
            scene.fail(camera.name, "recast", message)


def check_stereo(scene: _Scene) -> None:
    for v, d in scene.views.items():
        cam = d["camera"]
        pair, disp = cam.get("stereo_pair"), d.get("disparity")
        if not pair or v != pair[0] or disp is None or d["depth"] is None:
            continue
        depth, b, fx = d["depth"], float(cam["baseline"]), d["K"][0, 0]
        valid = depth > 0
        expected = np.where(valid, fx * b / np.where(valid, depth, 1), 0)
        if np.abs(disp - expected).max() > DISP_TOL:
            scene.fail(v, "stereo", "disparity != fx * baseline / depth")
        right = scene.views.get(pair[1])
        if right is None or right["depth"] is None:
            continue
        rel = right["w2c"] @ invert_rigid(d["w2c"])
        if not (np.allclose(rel[:3, :3], np.eye(3), atol=1e-5) and np.allclose(rel[:3, 3], [-b, 0, 0], atol=1e-5)):
            scene.fail(v, "stereo", f"{pair[1]} is not {pair[0]} moved by +baseline along x")
        errors = reprojection_errors(d, right)
        if len(errors) >= 200 and np.median(errors) > MV_MEDIAN_MAX:
            scene.fail(v, "stereo", f"left/right depth disagree: median |dz| {np.median(errors):.4f} m")


def check_barrier_pair(scene: _Scene) -> None:
    for v, d in scene.views.items():
        rgb, other, mask = d["rgb"], d.get("rgb_nobarrier"), d.get("barrier_mask")
        if rgb is None or other is None or mask is None:
            continue
        diff = np.abs(rgb.astype(np.float64) - other.astype(np.float64)).mean(-1)
        outside = mask == 0

        if outside.any() and np.median(diff[outside]) > BARRIER_OUTSIDE_MAX:
            scene.fail(v, "barrier", f"rgb and rgb_nobarrier differ by {np.median(diff[outside]):.1f} (median) "
                                     "outside the barrier")


def check_physics(scene: _Scene, catalog) -> None:
    """Re-simulate REST_SECONDS from the recorded poses: nothing may move more than REST_MOVE_MAX; items must be
    inside their tote when the scene was made requiring it."""
    import pybullet as p


    spec = scene.spec
    if not spec.items():
        return
    try:
        client = direct_client()
    except Exception as e:   # noqa: BLE001
        scene.fail(None, "physics", f"pybullet unavailable: {e}")
        return
    record = spec.physics or PhysicsRecord(steps=0, settled=True)
    try:
        p.setPhysicsEngineParameter(fixedTimeStep=record.time_step, deterministicOverlappingPairs=1,
                                    physicsClientId=client)
        bodies = build_world(spec, catalog, client)
        set_friction(bodies, record.friction, record.rolling_friction, client)
        start = {iid: body_pose(b, c, client)[:3, 3].copy() for iid, (b, c) in bodies.items()}
        for _ in range(int(REST_SECONDS / record.time_step)):
            p.stepSimulation(physicsClientId=client)
        moved = {iid: float(np.linalg.norm(body_pose(b, c, client)[:3, 3] - start[iid]))
                 for iid, (b, c) in bodies.items()}
    finally:
        p.disconnect(client)
    restless = {k: v for k, v in moved.items() if v > REST_MOVE_MAX}
    if restless:
        worst = max(restless, key=restless.get)
        scene.fail(None, "physics", f"items {sorted(restless)} not at rest: item {worst} moved "
                                    f"{restless[worst] * 1000:.1f} mm in {REST_SECONDS} s")
    if record.require_inside and any(o.role == "container" for o in spec.objects):
        outside = items_outside(spec, catalog, 0.005)
        if outside:
            scene.fail(None, "physics", f"items {outside} are outside their tote or compartment")


def check_overlap(scene: _Scene, catalog) -> None:
    """The render meshes of items, their containers and the floor share at most MAX_PENETRATION."""
    deep = [o for o in render_overlaps(scene.spec, catalog) if o.depth > MAX_PENETRATION]
    if deep:
        name = {FLOOR_ID: "the floor"}
        pairs = ", ".join(f"{name.get(o.source, o.source)} into {name.get(o.target, o.target)} by "
                          f"{1000 * o.depth:.1f} mm" for o in deep[:3])
        scene.fail(None, "overlap", f"render meshes interpenetrate beyond {1000 * MAX_PENETRATION:.0f} mm: {pairs}"
                                    + (f" (and {len(deep) - 3} more pairs)" if len(deep) > 3 else ""))


def verify_scene(path: Path, catalog=None, recaster=None, overlap_catalog=None) -> list[Finding]:
    """Every check of one scene folder; physics with a `catalog`, the re-cast check with a `recaster`
    (render.recast.scene_recaster(catalog), with a Mitsuba variant active), the render-mesh overlap check with an
    `overlap_catalog`."""
    scene = _Scene(Path(path))
    if not (scene.path / schema.SCENE_JSON).is_file():
        return [Finding(scene.name, None, "files", "scene.json is missing")]
    if _load(scene):
        for check in (check_depth, check_ids, check_multiview, check_crossview, check_stereo, check_barrier_pair):
            check(scene)
        if recaster is not None:
            check_recast(scene, recaster)
        if catalog is not None:
            try:
                check_physics(scene, catalog)
            except Exception as e:   # noqa: BLE001 - e.g. an asset missing from this machine's library
                scene.fail(None, "physics", f"cannot re-simulate: {type(e).__name__}: {e}")
        if overlap_catalog is not None:
            try:
                check_overlap(scene, overlap_catalog)
            except Exception as e:   # noqa: BLE001 - as above
                scene.fail(None, "overlap", f"cannot build the render meshes: {type(e).__name__}: {e}")
    return scene.findings


def scene_dirs(root: Path) -> list[Path]:
    """Every scene folder, complete or not (verify reports the incomplete ones instead of skipping them)."""
    root = Path(root)
    base = root / schema.SCENES if (root / schema.SCENES).is_dir() else root
    found = sorted(p for p in base.glob("[0-9]" * 6) if p.is_dir())
    return found or complete_scenes(root)
