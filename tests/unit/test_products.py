"""Product lines: every kind's products are closed outward meshes inside the retail size table, a product is the
same wherever it appears while distinct products differ, and the default pools draw products, not blobs."""
import numpy as np
import pytest
import trimesh

from datagen.assets.generators.products import PRODUCT_SIZES, product_params
from datagen.assets.generators.registry import CONVEX_KINDS, GENERATORS, generate
from datagen.recipe.models import load_recipe
from helpers import ROOT

SEEDS = (1, 2, 3)


def test_every_kind_has_a_sourced_size_row():
    assert set(PRODUCT_SIZES) == set(GENERATORS)
    for kind, row in PRODUCT_SIZES.items():
        assert len(row.source) > 20, kind
        assert all(0 < lo < hi for lo, hi in row.extent_mm), kind


@pytest.mark.parametrize("kind", sorted(PRODUCT_SIZES))
def test_products_are_closed_outward_and_within_their_sizes(kind):
    row = np.asarray(PRODUCT_SIZES[kind].extent_mm)
    extents = []
    for seed in SEEDS:
        item = generate(kind, product_params(kind, seed), seed)
        assert item.convex == (kind in CONVEX_KINDS)
        for part in item.parts:
            mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
            mesh.merge_vertices()
            assert mesh.is_watertight and mesh.is_winding_consistent, f"{kind} {seed} {part.name}"
            assert mesh.volume > 0, f"{kind} {seed} {part.name}: wound inward"
        ext = np.ptp(item.bounds, axis=0) * 1e3
        assert np.all(ext >= row[:, 0] - 0.5) and np.all(ext <= row[:, 1] + 0.5), (kind, seed, ext, row)
        extents.append(ext)
    assert len({tuple(np.round(e, 1)) for e in extents}) == len(SEEDS), f"{kind}: products share a size"


@pytest.mark.parametrize("kind", sorted(PRODUCT_SIZES))
def test_a_product_repeats_exactly_and_products_differ(kind):
    params = product_params(kind, 5)
    assert params == product_params(kind, 5)
    a, b = generate(kind, params, 5), generate(kind, params, 5)
    for pa, pb in zip(a.parts, b.parts):
        assert np.array_equal(pa.texture, pb.texture) and np.array_equal(pa.vertices, pb.vertices)
    for seed in (6, 7):
        assert product_params(kind, seed) != params
        other = generate(kind, product_params(kind, seed), seed)
        # the printed part (the first) differs in most of its pixels, not just in noise
        diff = np.abs(a.parts[0].texture.astype(int) - other.parts[0].texture.astype(int)).sum(axis=2) > 30
        assert diff.mean() > 0.05, f"{kind}: two products print nearly alike"


def test_default_pools_hold_products_not_blobs(catalog_unit):
    for name in ("shelf", "shelf_kiva", "tabletop", "tote", "tote_mvs", "tote_warehouse"):
        recipe = load_recipe(ROOT / "scenes" / f"{name}.yaml")
        ids = catalog_unit.resolve_pool(recipe.objects.pool)
        categories = {catalog_unit.item(a).category for a in ids}
        assert "blob" not in categories and not any(a.startswith("blob") for a in ids), name
        assert {"carton", "bottle", "jar", "book", "polybag", "folded_goods"} <= categories, name
    blobs = catalog_unit.resolve_pool(("category:blob",))           # still there, by name
    assert blobs == ("blob_000", "blob_001", "blob_002", "blob_003")


@pytest.fixture(scope="module")
def catalog_unit():
    from datagen.assets import load_catalog

    return load_catalog()
