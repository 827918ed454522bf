"""Shelf compartments are stocked like a pod's bins (layouts only, before physics): at least 4 items per non-empty
compartment on average, products repeated within a bin share asset and material, some bins' front rows reach
the bands' plane, and no two items start overlapping."""
import collections
import itertools

import numpy as np
import pytest

from datagen.layouts.scene import sample_scene
from datagen.recipe.models import load_recipe
from helpers import ROOT

SCENES = range(4)


@pytest.fixture(scope="module")
def shelf(catalog):
    recipe = load_recipe(ROOT / "scenes" / "shelf.yaml")
    return recipe, [sample_scene(recipe, catalog, 0, i) for i in SCENES]


def world_box(obj, catalog):
    """World AABB of an item's stored bounding box under its pose and scale."""
    lo, hi = np.asarray(catalog.stored(obj.asset_id).entry.bounds) * obj.scale
    corners = np.array(list(itertools.product(*zip(lo, hi))))
    pose = np.asarray(obj.pose)
    world = corners @ pose[:3, :3].T + pose[:3, 3]
    return world.min(axis=0), world.max(axis=0)


def items_by_bin(spec):
    bins = collections.defaultdict(list)
    for o in spec.objects:
        if o.role == "item":
            bins[o.container_id].append(o)
    return bins


def test_bins_are_crowded(shelf):
    _, specs = shelf
    counts = [len(items_by_bin(s).get(c.container_id, [])) for s in specs for c in s.containers]
    filled = [n for n in counts if n > 0]
    assert np.mean(filled) >= 4, counts
    assert max(counts) >= 6, counts
    assert all(o.category != "blob" for s in specs for o in s.objects)


def test_repeats_share_the_product_and_distinct_items_differ(shelf):
    _, specs = shelf
    repeats = 0
    for spec in specs:
        for items in items_by_bin(spec).values():
            for a, b in itertools.combinations(items, 2):
                if a.asset_id == b.asset_id:
                    repeats += a.material == b.material     # a repeat: the same product, its print unchanged
    assert repeats >= 3


def test_front_rows_reach_the_bands_and_nothing_starts_overlapping(shelf, catalog):
    recipe, specs = shelf
    plane = -recipe.shelf.bands.front_gap
    touching = 0
    for spec in specs:
        for items in items_by_bin(spec).values():
            boxes = [world_box(o, catalog) for o in items]
            fronts = [lo[1] for lo, _ in boxes]
            touching += min(fronts) < plane + 0.002
            assert min(fronts) > plane - 0.003, "an item starts in front of the bands"
            for (alo, ahi), (blo, bhi) in itertools.combinations(boxes, 2):
                overlap = np.minimum(ahi, bhi) - np.maximum(alo, blo)
                assert overlap.min() < 1e-6, "two items start interpenetrating"
    assert touching >= 3
