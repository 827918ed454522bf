"""SceneSpec -> Mitsuba scene dict as plain data (numbers, strings, lists, numpy arrays; objects.py makes it
Mitsuba's): a pure function of the spec and the active variant (its plugin names and spectra), no rendering."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.assets import Catalog, Part
from datagen.geometry.barriers import barrier_part
from datagen.geometry.cameras import mitsuba_to_world
from datagen.geometry.objects import object_geometry
from datagen.geometry.transforms import apply
from datagen.materials.looks import part_class
from datagen.materials.textures import srgb_to_linear
from datagen.render.emitters import emission_dict, environment_dict, film_dict, panel_dict
from datagen.render.integrator import register
from datagen.render.materials import to_mitsuba
from datagen.render.objects import MESH
from datagen.spec.models import CameraSpec, RenderSpec, SceneSpec


@dataclass(frozen=True)
class Label:
    """What ground truth reports for a surface hit on one shape."""

    instance: int
    semantic: int
    material: int


def shape_key(instance_id: int) -> str:
    return f"obj_{instance_id:05d}"


def barrier_key(instance_id: int) -> str:
    return f"barrier_{instance_id:05d}"


def mesh_dict(name: str, part: Part, pose: np.ndarray, bsdf: dict) -> dict:
    """A plain mesh node (objects.py makes it an mi.Mesh) of a part placed by a rigid pose, with `bsdf`."""
    vertices = apply(pose, part.vertices)
    normals = np.asarray(part.normals, dtype=np.float64) @ pose[:3, :3].T   # rigid pose: rotate normals alike
    node = {"type": MESH, "name": name, "bsdf": bsdf,
            "vertex_positions": np.ascontiguousarray(vertices, dtype=np.float32),
            "vertex_normals": np.ascontiguousarray(normals, dtype=np.float32),
            "faces": np.ascontiguousarray(part.faces, dtype=np.uint32)}
    if part.uv is not None:
        # our uv follow OBJ (origin bottom-left); Mitsuba's bitmap lookup has its origin at the top-left
        node["vertex_texcoords"] = np.ascontiguousarray(np.c_[part.uv[:, 0], 1.0 - part.uv[:, 1]], dtype=np.float32)
    if part.colors is not None:
        node["vertex_color"] = np.ascontiguousarray(srgb_to_linear(part.colors), dtype=np.float32)
    return node


def sensor_dict(camera: CameraSpec, render: RenderSpec) -> dict:
    return {
        "type": "perspective", "fov": camera.fov_x_deg, "fov_axis": "x", "near_clip": 0.01, "far_clip": 1000.0,
        "to_world": [["matrix", mitsuba_to_world(np.asarray(camera.world_to_camera)).tolist()]],
        "film": film_dict(render, camera.width, camera.height),
        "sampler": {"type": render.sampler},
    }


def batchable(spec: SceneSpec) -> bool:
    """Several views of one size render in one pass through Mitsuba's batch sensor."""
    return len(spec.cameras) > 1 and len({(c.width, c.height) for c in spec.cameras}) == 1


def batch_sensor_dict(spec: SceneSpec) -> dict:
    """All views side by side on one film (view k in columns k*W .. (k+1)*W), one kernel, one pass."""
    first = spec.cameras[0]
    batch = {"type": "batch", "film": film_dict(spec.render, first.width * len(spec.cameras), first.height),
             "sampler": {"type": spec.render.sampler}}
    for k, camera in enumerate(spec.cameras):
        batch[f"view_{k:03d}"] = sensor_dict(camera, spec.render)
    return batch


def build_scene_dict(spec: SceneSpec, catalog: Catalog, bsdfs: list | None = None) -> tuple[dict, dict[str, Label]]:
    """The Mitsuba dict of a scene (one sensor per camera, in order) and the label of every shape key; `bsdfs`,
    when given, collects the BSDF dict of every shape (kernel_palette checks them). Plain data throughout:
    objects.to_objects turns it into what mi.load_dict takes."""
    def shape_bsdf(material, part=None, texture=None) -> dict:
        bsdf = to_mitsuba(material, part, texture)
        if bsdfs is not None:
            bsdfs.append(bsdf)
        return bsdf

    scene: dict = {"type": "scene"}
    labels: dict[str, Label] = {}
    for camera in spec.cameras:
        scene[f"sensor_{camera.name}"] = sensor_dict(camera, spec.render)
    if batchable(spec):
        scene["sensor_batch"] = batch_sensor_dict(spec)
    environment = environment_dict(spec.lights.environment)
    if environment is not None:
        scene["environment"] = environment

    floor = spec.floor
    scene["floor"] = {
        "type": "rectangle", "bsdf": shape_bsdf(floor.material),
        "to_world": [["translate", [0, 0, floor.height]], ["scale", [floor.half_extent] * 2 + [1]]],
    }
    labels["floor"] = Label(floor.instance_id, floor.semantic_id, floor.material_class)

    for obj in spec.objects:
        if obj.role == "packaging":   # drawn from its barrier below
            continue
        key = shape_key(obj.instance_id)
        geo = object_geometry(obj, catalog)
        pose = np.asarray(obj.pose, dtype=np.float64)
        if geo.sphere_radius is not None:
            scene[key] = {"type": "sphere", "center": pose[:3, 3].tolist(), "radius": geo.sphere_radius,
                          "bsdf": shape_bsdf(obj.material)}
            labels[key] = Label(obj.instance_id, obj.semantic_id, obj.material_class)
            continue
        apart = {b.params["part"] for b in spec.barriers if b.kind == "asset_part" and b.item_id == obj.instance_id}
        for k, (part, texture) in enumerate(zip(geo.parts, geo.texture_files)):
            if k in apart:   # drawn as its own instance, from its barrier below
                continue
            part_key = key if len(geo.parts) == 1 else f"{key}_p{k}"
            scene[part_key] = mesh_dict(part_key, part, pose, shape_bsdf(obj.material, part, texture))
            labels[part_key] = Label(obj.instance_id, obj.semantic_id, part_class(obj.material, part))

    for barrier in spec.barriers:
        key = barrier_key(barrier.instance_id)
        part = barrier_part(barrier, spec, catalog)
        scene[key] = mesh_dict(key, part, np.eye(4), shape_bsdf(barrier.material, part))
        labels[key] = Label(barrier.instance_id, barrier.semantic_id, barrier.material_class)

    light = spec.lights.sphere
    if light is not None:
        scene["light"] = {"type": "sphere", "center": list(light.position), "radius": light.radius,
                          "emitter": {"type": "area", "radiance": emission_dict(light.emission)}}
        labels["light"] = Label(0, int(_class_id(spec, "light")), 0)
    for k, panel in enumerate(spec.lights.panels):
        scene[f"light_panel_{k}"] = panel_dict(panel, f"light_panel_{k}")
        labels[f"light_panel_{k}"] = Label(0, int(_class_id(spec, "light")), 0)
    scene["integrator"] = integrator_dict(spec, scene)
    return scene, labels


THIN_BSDFS = ("thindielectric", "datagen_thindielectric")    # straight-through (null) transmission: shadow rays may cross them


def _has_thin_sheet(node) -> bool:
    if isinstance(node, dict):
        return node.get("type") in THIN_BSDFS or any(_has_thin_sheet(v) for v in node.values())
    return False


def has_thin_sheets(scene: dict) -> bool:
    """Whether any shape of a scene dict (meshes included: their nodes carry their BSDF dicts) has a thin sheet."""
    return any(isinstance(value, dict) and _has_thin_sheet(value.get("bsdf")) for value in scene.values())


def integrator_dict(spec: SceneSpec, scene: dict) -> dict:
    """`path`, or datagen's thin-barrier path tracer (datagen/integrator.py) where it can help: render.integrator
    "auto" picks it when the scene holds a thin sheet. Both take the same max depth and Russian roulette."""
    name = spec.render.integrator
    if name == "auto":
        # the clamp is datagen_path's: stock path has none
        name = "datagen_path" if has_thin_sheets(scene) or spec.render.clamp else "path"
    if name == "datagen_path":
        register()
    integrator = {"type": name, "max_depth": spec.render.max_depth, "rr_depth": spec.render.rr_depth}
    if spec.render.clamp:
        if name != "datagen_path":
            raise ValueError(f"render.clamp needs integrator datagen_path or auto, not {name}")
        integrator["clamp"] = spec.render.clamp
    return integrator


def without_barriers(scene: dict, spec: SceneSpec, only_ignored: bool = False) -> dict:
    """The same scene dict less its barrier shapes (or only the ignored ones: the scene `depth` describes);
    meshes are shared, not copied, and the integrator stays the one the full scene chose, so paired renders
    differ only by the barriers."""
    drop = {barrier_key(b.instance_id) for b in spec.barriers if b.ignored or not only_ignored}
    return {k: v for k, v in scene.items() if k not in drop}


def _class_id(spec: SceneSpec, name: str) -> int:
    return next(int(k) for k, v in spec.classes["semantic"].items() if v == name)
