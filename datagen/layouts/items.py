"""One item's shape and material as the layouts (tote, shelf) draw them."""
from __future__ import annotations

import numpy as np

from datagen.assets import Catalog
from datagen.materials.families import sample_family
from datagen.materials.looks import CLASS_PRESETS, asset_material
from datagen.recipe.models import Recipe
from datagen.spec.models import BarrierSpec, MaterialSpec, ObjectSpec, Primitive


def item_shape(catalog: Catalog, asset_id: str, size: float, scale: float, rng: np.random.Generator):
    """(scale, primitive, bbox centre in object coords, bounding radius, stored asset or None) of one item.

    Primitives are sized by the recipe's `size`; stored assets keep their metric size times `scale`."""
    item = catalog.item(asset_id)
    if item.primitive is not None:
        if item.primitive == "box":
            dims = (size, size * rng.uniform(0.4, 1.0), size * rng.uniform(0.3, 1.0))
            prim = Primitive(type="box", size=tuple(float(d) for d in dims))
        elif item.primitive == "sphere":
            prim = Primitive(type="sphere", radius=float(size * rng.uniform(0.25, 0.5)))
            dims = (2 * prim.radius,) * 3
        else:
            prim = Primitive(type="cylinder", radius=float(size * rng.uniform(0.2, 0.4)), height=float(size))
            dims = (2 * prim.radius, 2 * prim.radius, prim.height)
        return 1.0, prim, np.zeros(3), 0.5 * float(np.linalg.norm(dims)), None
    stored = catalog.stored(asset_id)
    lo, hi = np.asarray(stored.entry.bounds) * scale
    return float(scale), None, (lo + hi) / 2, 0.5 * float(np.linalg.norm(hi - lo)), stored


def item_material(recipe: Recipe, key: str, rng: np.random.Generator, has_look: bool, default_class: int) -> MaterialSpec:
    """One item's material from a recipe key: a family, FAMILY/VARIANT, or "asset" (the asset's own look)."""
    textureless = recipe.objects.textureless
    if key == "asset":
        return asset_material(rng, has_look, default_class, textureless)
    name, _, variant = key.partition("/")
    return sample_family(recipe.material_families[name], rng, variant=variant or None, has_appearance=has_look,
                         textureless=textureless)


def half_extents(primitive: Primitive | None, stored, scale: float) -> np.ndarray:
    """Half the bounding box of an item in object coordinates, around the centre item_shape reports."""
    if primitive is None:
        lo, hi = np.asarray(stored.entry.bounds) * scale
        return (hi - lo) / 2
    if primitive.type == "box":
        return np.asarray(primitive.size) / 2
    if primitive.type == "sphere":
        return np.full(3, primitive.radius)
    return np.array([primitive.radius, primitive.radius, primitive.height / 2])


def item_volume(primitive: Primitive | None, stored, scale: float) -> float:
    """Solid volume (m^3) of an item: the asset's recorded volume, or the primitive's."""
    if primitive is None:
        return float(stored.entry.mass.volume) * scale**3
    if primitive.type == "box":
        return float(np.prod(primitive.size))
    if primitive.type == "sphere":
        return 4 / 3 * np.pi * primitive.radius**3
    return np.pi * primitive.radius**2 * primitive.height


def pick(weights: dict[str, float], rng: np.random.Generator) -> str:
    """A key drawn with the given weights (keys in sorted order, so the draw does not depend on dict order)."""
    keys = sorted(weights)
    p = np.array([weights[k] for k in keys], dtype=np.float64)
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


def spawn_points(radii: np.ndarray, footprint, z0: float, gap: float, rng: np.random.Generator,
                  tries: int = 40) -> np.ndarray:
    """Spawn centres (tote frame) for bounding spheres of `radii`, in layers from z0 up: each sphere takes a random
    spot over the footprint that clears the spheres already in its layer, else opens the next layer. Layers
    never overlap, so nothing starts interpenetrating, and a layer holds as many items as fit side by side."""
    half = np.asarray(footprint, dtype=np.float64) / 2
    points, layer, layer_z, layer_r = [], [], z0, 0.0
    for r in radii:
        slack = np.maximum(half - r, 0.0)
        spot = None
        for _ in range(tries):
            xy = rng.uniform(-slack, slack)
            if all(np.hypot(*(xy - q)) >= r + rq + gap for q, rq in layer):
                spot = xy
                break
        if spot is None:                       # the layer is full: start the next one above it
            layer_z += 2 * layer_r + gap
            layer, layer_r = [], 0.0
            spot = rng.uniform(-slack, slack)
        layer.append((spot, r))
        layer_r = max(layer_r, r)
        points.append((spot, r, layer_z))
    # every sphere of a layer sits on the layer's floor
    return np.array([[*xy, z + r] for xy, r, z in points])


PART_SEMANTICS = {4: "soft_packaging", 5: "hard_packaging"}   # a fixed-class part's semantic class; others: the item's


def fixed_class_parts(objects: tuple[ObjectSpec, ...], barriers: tuple[BarrierSpec, ...], catalog: Catalog
                      ) -> tuple[tuple[ObjectSpec, ...], tuple[BarrierSpec, ...]]:
    """Items' parts whose material class is fixed and differs from the item's (a blister card's clear bubble)
    become instances of their own: a barrier that draws the part where the item lies (ignored like film when
    it is soft plastic, else solid) and, when solid, an object of role packaging, as tabletop packaging is.
    Every instance then has the one material class scene.json lists for it."""
    next_id = max([o.instance_id for o in objects] + [b.instance_id for b in barriers], default=0) + 1
    new_objects, new_barriers = [], []
    for item in objects:
        if item.role != "item" or item.primitive is not None:
            continue
        for k, record in enumerate(catalog.stored(item.asset_id).entry.parts):
            if record.material_class is None or record.material_class == item.material_class:
                continue
            cls = record.material_class
            material = MaterialSpec(family="asset", material_class=cls, bsdf=dict(CLASS_PRESETS[cls]))
            semantic = catalog.semantic_id(PART_SEMANTICS[cls]) if cls in PART_SEMANTICS else item.semantic_id
            barrier = BarrierSpec(instance_id=next_id, kind="asset_part", ignored=cls == 4, semantic_id=semantic,
                                  material_class=cls, material=material, params={"part": k},
                                  container_id=item.container_id, item_id=item.instance_id)
            new_barriers.append(barrier)
            if not barrier.ignored:
                new_objects.append(ObjectSpec(instance_id=next_id, asset_id=item.asset_id,
                                              category=PART_SEMANTICS.get(cls, item.category),
                                              role="packaging", semantic_id=semantic, material_class=cls,
                                              scale=item.scale, asset_key=item.asset_key, pose=item.pose,
                                              material=material, container_id=item.container_id,
                                              item_id=item.instance_id))
            next_id += 1
    return objects + tuple(new_objects), barriers + tuple(new_barriers)
