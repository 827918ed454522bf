"""The tote domain: items dropped into a (randomly rotated) tote on the floor, or onto the floor, the camera or rig
above looking down."""
from __future__ import annotations

import math

import numpy as np

from datagen.assets import Catalog
from datagen.geometry.cameras import intrinsics, look_at
from datagen.geometry.transforms import apply, quat_to_matrix, random_quaternion, rigid, rot_z
from datagen.layouts.base import Layout, register
from datagen.layouts.cameras import single_or_stereo
from datagen.layouts.items import item_material, item_shape, spawn_points
from datagen.materials.looks import diffuse
from datagen.recipe.models import CameraCfg, Recipe
from datagen.spec.models import CameraSpec, ObjectSpec, Primitive, matrix


def _cameras(cfg: CameraCfg, rng: np.random.Generator, target: np.ndarray) -> tuple[CameraSpec, ...]:
    """cam0 (or a stereo pair) above the tote looking down, or the rig's views view0.. all looking at the
    (jittered) target."""
    width, height = cfg.resolution
    K = matrix(intrinsics(width, height, cfg.fov_deg))
    target = target + np.asarray(cfg.target_jitter.sample(rng))
    if cfg.rig is None:
        jitter = np.asarray(cfg.xy_jitter.sample(rng))
        eye = (float(jitter[0]), float(jitter[1]), float(cfg.height.sample(rng)))
        return single_or_stereo(cfg, rng, look_at(eye, target, up=(0.0, 1.0, 0.0)))
    rig = cfg.rig
    radius, elevation = float(rig.radius.sample(rng)), float(rig.height.sample(rng))
    start = math.radians(float(rig.start_deg.sample(rng)))
    if rig.positions is not None:
        eyes = [np.asarray(p, dtype=np.float64) for p in rig.positions]
    else:
        angles = start + 2 * math.pi * np.arange(rig.count) / rig.count
        eyes = [np.array([target[0] + radius * math.cos(a), target[1] + radius * math.sin(a), elevation]) for a in angles]
    views = []
    for k, eye in enumerate(eyes):
        eye = eye + np.asarray(rig.jitter.sample(rng))
        w2c = look_at(eye, target, up=(0.0, 0.0, 1.0))   # image up = world up: the horizon stays level
        views.append(CameraSpec(name=f"view{k}", width=width, height=height, fov_x_deg=cfg.fov_deg, K=K,
                                world_to_camera=matrix(w2c)))
    return tuple(views)


@register("tote")
def sample_tote(recipe: Recipe, catalog: Catalog, layout: np.random.Generator, mats: np.random.Generator,
                cams: np.random.Generator) -> Layout:
    """Items dropped into a tote on the floor (or onto the floor), the camera above looking down."""
    # the tote stands on the floor (z = 0); its origin is the centre of the inner floor's top face
    inner = tuple(float(v) for v in recipe.tote.inner_size.sample(layout))
    wall = float(recipe.tote.wall_thickness.sample(layout))
    yaw = math.radians(float(recipe.tote.yaw_deg.sample(layout)))
    tote_pose = rigid(rot_z(yaw), (0.0, 0.0, wall))
    has_tote = bool(layout.uniform() < recipe.tote.probability)   # else the items land on the floor, same footprint
    pool = catalog.resolve_pool(recipe.objects.pool)
    families = sorted(recipe.objects.materials)
    weights = np.array([recipe.objects.materials[f] for f in families], dtype=np.float64)

    count = int(recipe.objects.count.sample(layout))
    shapes = []
    for _ in range(count):
        asset_id = pool[int(layout.integers(len(pool)))]
        shapes.append((asset_id, *item_shape(catalog, asset_id, float(recipe.objects.size.sample(layout)),
                                              float(recipe.objects.scale.sample(layout)), layout),
                       quat_to_matrix(random_quaternion(layout))))
    drop = recipe.objects.drop_height
    floor_z = (drop - wall) if drop is not None else inner[2] + recipe.objects.drop_gap
    spots = spawn_points(np.array([s[4] for s in shapes]), inner[:2], floor_z, recipe.objects.drop_gap, layout)

    objects = []
    for k, ((asset_id, scale, prim, centre, radius, stored, rotation), spot_local) in enumerate(zip(shapes, spots)):
        item = catalog.item(asset_id)
        spot = apply(tote_pose, spot_local[None])[0]
        pose = rigid(rotation, spot - rotation @ centre)   # bbox centre lands on the spawn point
        family = families[int(mats.choice(len(families), p=weights / weights.sum()))]
        has_look = stored is not None and any(r.texture or r.vertex_colors for r in stored.entry.parts)
        # each item's material has its own generator: one family's draws never shift another item's material
        item_rng = np.random.default_rng(int(mats.integers(0, 2**63 - 1)))
        material = item_material(recipe, family, item_rng, has_look, stored.entry.default_material_class if stored else 1)
        objects.append(ObjectSpec(instance_id=k + 1, asset_id=asset_id, category=item.category,
                                  semantic_id=catalog.semantic_id(item.category), material_class=material.material_class,
                                  scale=scale, asset_key=stored.entry.import_key if stored else None,
                                  pose=matrix(pose), material=material, primitive=prim))
    tote_material = diffuse(recipe.tote.color.sample(mats))
    if has_tote:
        objects.append(ObjectSpec(instance_id=count + 1, asset_id="tote", category="tote", role="container",
                                  semantic_id=catalog.semantic_id("tote"), material_class=tote_material.material_class,
                                  pose=matrix(tote_pose), material=tote_material,
                                  primitive=Primitive(type="tote", inner_size=inner, wall_thickness=wall)))
    cameras = _cameras(recipe.camera, cams, target=np.array([0.0, 0.0, wall]))
    return Layout(tuple(objects), cameras)


