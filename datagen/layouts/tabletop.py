"""The tabletop layout: one or a few items on a table or conveyor, each wrapped in soft film, packed in a hard
clear shell, or bare (drawn with the recipe's ratio), dropped by physics as packages, and a (stereo) camera
looking down from a random direction. World frame: the table's top surface is centred over the origin."""
from __future__ import annotations

import math

import numpy as np

from datagen.assets import Catalog
from datagen.geometry.cameras import look_at
from datagen.geometry.objects import primitive_geometry
from datagen.geometry.packaging import package_mesh
from datagen.geometry.transforms import quat_to_matrix, random_quaternion, rigid
from datagen.layouts.base import Layout, register
from datagen.layouts.cameras import single_or_stereo
from datagen.layouts.items import item_material, item_shape, pick, spawn_points
from datagen.materials.looks import diffuse
from datagen.recipe.models import HardShellCfg, Recipe, SoftWrapCfg
from datagen.spec.models import BarrierSpec, CameraSpec, MaterialSpec, ObjectSpec, Primitive, matrix

TOP_THICKNESS = 0.03        # m, table top slab
LEG = 0.045                 # m, square legs and conveyor rails
RAIL_GAP = 0.006            # m between the belt and its rails (no flush seams)
DROP_GAP = 0.01             # m between spawned packages, and above the table


def _static(instance_id: int, asset_id: str, semantic_id: int, material: MaterialSpec, boxes) -> ObjectSpec:
    return ObjectSpec(instance_id=instance_id, asset_id=asset_id, category="table", role="container",
                      semantic_id=semantic_id, material_class=material.material_class, pose=matrix(np.eye(4)),
                      material=material, primitive=Primitive(type="boxes", boxes=tuple(boxes)))


def _rng(parent: np.random.Generator) -> np.random.Generator:
    return np.random.default_rng(int(parent.integers(0, 2**63 - 1)))


def table_objects(recipe: Recipe, catalog: Catalog, layout, mats, first_id: int) -> tuple[list[ObjectSpec], float]:
    """A table (top slab on four legs) or a conveyor (dark belt between side rails on a base); returns them and
    the height of the surface items lie on."""
    cfg = recipe.tabletop.table
    semantic = catalog.semantic_id("table")
    kind = pick(cfg.kinds, layout)
    sx, sy = (float(v) for v in cfg.size.sample(layout))
    height = float(cfg.height.sample(layout))
    frame = item_material(recipe, pick(cfg.table_materials, mats), _rng(mats), False, 1)
    if kind == "table":
        legs = [((x * (sx / 2 - 0.06), y * (sy / 2 - 0.06), (height - TOP_THICKNESS) / 2),
                 (LEG / 2, LEG / 2, (height - TOP_THICKNESS) / 2)) for x in (-1, 1) for y in (-1, 1)]
        top = ((0.0, 0.0, height - TOP_THICKNESS / 2), (sx / 2, sy / 2, TOP_THICKNESS / 2))
        return [_static(first_id, "table", semantic, frame, [top, *legs])], height
    width = float(cfg.conveyor_width.sample(layout))
    belt = ((0.0, 0.0, height - TOP_THICKNESS / 2), (sx / 2, width / 2, TOP_THICKNESS / 2))
    rail_y = width / 2 + RAIL_GAP + LEG / 2
    rails = [((0.0, s * rail_y, height + 0.02 - 0.05), (sx / 2, LEG / 2, 0.05)) for s in (-1, 1)]
    base = ((0.0, 0.0, (height - TOP_THICKNESS - RAIL_GAP) / 2), (sx / 2 - 0.05, width / 2 - 0.05,
                                                                (height - TOP_THICKNESS - RAIL_GAP) / 2))
    return [_static(first_id, "conveyor_belt", semantic, diffuse(cfg.belt_color.sample(mats)), [belt]),
            _static(first_id + 1, "conveyor_frame", semantic, frame, [*rails, base])], height


def item_vertices(primitive: Primitive | None, stored, scale: float) -> np.ndarray:
    """The item's render-mesh vertices in object coordinates (what packaging is fitted around)."""
    if primitive is not None:
        return primitive_geometry(primitive).vertices
    return np.vstack([p.vertices for p in stored.parts]) * scale


def soft_params(cfg: SoftWrapCfg, rng: np.random.Generator) -> dict:
    bag = bool(rng.uniform() < cfg.bag_probability)
    header = bag and bool(rng.uniform() < cfg.header_probability)
    amplitude = cfg.wrinkle_amplitude_bag if bag else cfg.wrinkle_amplitude_shrink
    wrinkles = []
    for _ in range(int(cfg.wrinkles.sample(rng))):
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        wrinkles.append([*map(float, direction), float(cfg.wrinkle_frequency.sample(rng)),
                         float(rng.uniform(0, 2 * math.pi)), float(amplitude.sample(rng))])
    return {"style": "bag" if bag else "shrink", "offset": float((cfg.offset_bag if bag else cfg.offset_shrink).sample(rng)),
            "seal_length": float(cfg.seal_length.sample(rng)) if bag else 0.0,
            "header_length": float(cfg.header_length.sample(rng)) if header else 0.0,
            "edge": cfg.edge, "wrinkles": wrinkles}


def hard_params(cfg: HardShellCfg, rng: np.random.Generator) -> dict:
    return {"style": "blister" if rng.uniform() < cfg.blister_probability else "clamshell",
            "margin": float(cfg.margin.sample(rng)), "wall": float(cfg.wall.sample(rng)),
            "corner_radius": float(cfg.corner_radius.sample(rng)), "card_margin": float(cfg.card_margin.sample(rng)),
            "card_thickness": float(cfg.card_thickness.sample(rng)), "card_gap": 0.0005}


def packages(recipe: Recipe, catalog: Catalog, kind: str, item_id: int, mats, layout, first_id: int) -> list[BarrierSpec]:
    """The barrier shapes wrapping one item: soft film (ignored by `depth`), or a hard shell (kept) and, for a
    blister, its card."""
    cfg = recipe.tabletop.packaging
    if kind == "none":
        return []
    if kind == "soft":
        material = item_material(recipe, pick(cfg.soft.materials, mats), _rng(mats), False, 4)
        return [BarrierSpec(instance_id=first_id, kind="soft_wrap", ignored=True, item_id=item_id,
                            semantic_id=catalog.semantic_id("soft_packaging"), material_class=material.material_class,
                            material=material, params=soft_params(cfg.soft, layout))]
    params = hard_params(cfg.hard, layout)
    material = item_material(recipe, pick(cfg.hard.materials, mats), _rng(mats), False, 5)
    card = item_material(recipe, pick(cfg.hard.card_materials, mats), _rng(mats), False, 1)
    shells = [BarrierSpec(instance_id=first_id, kind="hard_shell", ignored=False, item_id=item_id,
                          semantic_id=catalog.semantic_id("hard_packaging"), material_class=material.material_class,
                          material=material, params=params)]
    if params["style"] == "blister":
        shells.append(BarrierSpec(instance_id=first_id + 1, kind="card", ignored=False, item_id=item_id,
                                  semantic_id=catalog.semantic_id("hard_packaging"), material_class=card.material_class,
                                  material=card, params=params))
    return shells


def table_cameras(recipe: Recipe, height: float, rng: np.random.Generator) -> tuple[CameraSpec, ...]:
    view = recipe.tabletop.view
    target = np.array([0.0, 0.0, height]) + np.asarray(view.target_jitter.sample(rng))
    distance = float(view.distance.sample(rng))
    elevation, azimuth = math.radians(float(view.elevation_deg.sample(rng))), math.radians(float(view.azimuth_deg.sample(rng)))
    eye = target + distance * np.array([math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth),
                                        math.sin(elevation)])
    return single_or_stereo(recipe.camera, rng, look_at(eye, target, up=(0.0, 0.0, 1.0)))


@register("tabletop", paired=True, packaging_mask=True)
def sample_tabletop(recipe: Recipe, catalog: Catalog, layout: np.random.Generator, mats: np.random.Generator,
                    cams: np.random.Generator) -> Layout:
    cfg = recipe.tabletop
    statics, height = table_objects(recipe, catalog, layout, mats, first_id=1)
    pool = catalog.resolve_pool(recipe.objects.pool)
    count = int(cfg.count.sample(layout))
    first_item = len(statics) + 1
    next_barrier = first_item + count
    drawn, barriers = [], []
    for k in range(count):
        asset_id = pool[int(layout.integers(len(pool)))]
        scale, prim, centre, _, stored = item_shape(catalog, asset_id, float(recipe.objects.size.sample(layout)),
                                                    float(recipe.objects.scale.sample(layout)), layout)
        kind = pick(cfg.packaging.types, layout)
        vertices = item_vertices(prim, stored, scale)
        if kind == "hard" and np.ptp(vertices, axis=0).max() > cfg.packaging.hard.max_item_size:
            kind = "soft"
        wraps = packages(recipe, catalog, kind, first_item + k, mats, layout, next_barrier)
        next_barrier += len(wraps)
        outline = np.vstack([vertices, *(package_mesh(w.kind, vertices, w.params).vertices for w in wraps)])
        radius = float(np.linalg.norm(outline - centre, axis=1).max())
        drawn.append((asset_id, scale, prim, centre, stored, radius, quat_to_matrix(random_quaternion(layout))))
        barriers += wraps
    spots = spawn_points(np.array([d[5] for d in drawn]), (2 * cfg.spread, 2 * cfg.spread), height + DROP_GAP,
                          DROP_GAP, layout)
    objects = list(statics)
    for k, ((asset_id, scale, prim, centre, stored, _, rotation), spot) in enumerate(zip(drawn, spots)):
        item = catalog.item(asset_id)
        has_look = stored is not None and any(r.texture or r.vertex_colors for r in stored.entry.parts)
        material = item_material(recipe, pick(recipe.objects.materials, mats), _rng(mats), has_look,
                                 stored.entry.default_material_class if stored else 1)
        objects.append(ObjectSpec(instance_id=first_item + k, asset_id=asset_id, category=item.category,
                                  semantic_id=catalog.semantic_id(item.category), material_class=material.material_class,
                                  scale=scale, asset_key=stored.entry.import_key if stored else None,
                                  pose=matrix(rigid(rotation, spot - rotation @ centre)), material=material,
                                  primitive=prim))
    poses = {o.instance_id: o.pose for o in objects}
    for b in barriers:
        if not b.ignored:   # solid ground truth: listed among the objects too, under the barrier's instance id
            objects.append(ObjectSpec(instance_id=b.instance_id, asset_id=b.kind, category="hard_packaging",
                                      role="packaging", semantic_id=b.semantic_id, material_class=b.material_class,
                                      pose=poses[b.item_id], material=b.material, item_id=b.item_id))
    return Layout(objects=tuple(objects), cameras=table_cameras(recipe, height, cams), barriers=tuple(barriers))
