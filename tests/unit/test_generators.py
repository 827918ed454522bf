"""Procedural warehouse items: closed outward meshes, sane normals / UVs / textures, exact sizes, determinism."""
import math

import numpy as np
import pytest
import trimesh

from datagen.assets.generators.registry import DEFAULT_CATEGORIES, DEFAULT_ITEMS, GENERATORS, PARAMETERS, generate
from datagen.assets.generators.labels import TEXTURE_SIZE

SEED = 7
ITEM_IDS = sorted(DEFAULT_ITEMS)


@pytest.fixture(scope="module")
def items():
    return {item_id: generate(kind, params, SEED) for item_id, (kind, params) in DEFAULT_ITEMS.items()}


def expected_size(kind: str, p: dict) -> tuple[float, float, float]:
    """Bounding-box extents (x, y, z) each kind promises for its parameters."""
    if kind == "carton":
        return tuple(p["size"])
    if kind in ("can", "bottle"):                  # bottle height includes the cap
        return (2 * p["radius"], 2 * p["radius"], p["height"])
    if kind == "pouch":
        return (p["width"], p["thickness"], p["height"])
    if kind == "blister":                          # the bubble stands out of the card's front (-y)
        return (p["card_width"], p["card_thickness"] + p["bubble_depth"], p["card_height"])
    if kind == "tube":                             # flattened end: the round tube's half perimeter wide
        return (math.pi * p["radius"], 2 * p["radius"], p["length"])
    raise AssertionError(kind)


def welded(part) -> trimesh.Trimesh:
    mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
    mesh.merge_vertices()
    return mesh


def face_normals(part) -> tuple[np.ndarray, np.ndarray]:
    tri = part.vertices[part.faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = np.linalg.norm(n, axis=1) / 2
    return n / (2 * area[:, None]), area


def union(item) -> trimesh.Trimesh:
    offsets = np.cumsum([0] + [len(p.vertices) for p in item.parts])
    return trimesh.Trimesh(np.concatenate([p.vertices for p in item.parts]),
                           np.concatenate([p.faces + o for p, o in zip(item.parts, offsets)]))


def test_registry_is_consistent():
    assert set(GENERATORS) == set(PARAMETERS) == {"carton", "can", "bottle", "pouch", "blister", "tube", "jar", "book",
                                                  "folded", "polybag"}
    assert set(DEFAULT_CATEGORIES) == set(DEFAULT_ITEMS) and len(DEFAULT_ITEMS) >= 12
    for item_id, (kind, params) in DEFAULT_ITEMS.items():
        assert DEFAULT_CATEGORIES[item_id] == kind
        assert set(params) <= set(PARAMETERS[kind])
    for kind in GENERATORS:                         # defaults alone make a valid item
        assert generate(kind, {}, 0).parts


@pytest.mark.parametrize("item_id", ITEM_IDS)
def test_parts_are_closed_and_outward(items, item_id):
    for part in items[item_id].parts:
        v, f = part.vertices, part.faces
        assert v.ndim == 2 and v.shape[1] == 3 and v.dtype == np.float64, part.name
        assert np.issubdtype(f.dtype, np.integer) and f.shape[1] == 3 and f.min() >= 0 and f.max() < len(v)
        assert len(np.unique(f)) == len(v), f"{part.name}: unreferenced vertices"
        assert face_normals(part)[1].min() > 1e-12, f"{part.name}: degenerate triangles"
        mesh = welded(part)
        assert mesh.is_watertight, part.name
        assert mesh.is_winding_consistent, part.name
        assert mesh.volume > 0, f"{part.name}: wound inward"


@pytest.mark.parametrize("item_id", ITEM_IDS)
def test_normals_are_unit_and_outward(items, item_id):
    for part in items[item_id].parts:
        assert part.normals.shape == part.vertices.shape
        np.testing.assert_allclose(np.linalg.norm(part.normals, axis=1), 1.0, atol=1e-9)
        fn, area = face_normals(part)
        dots = np.einsum("fcj,fj->fc", part.normals[part.faces], fn)       # each corner vs its face
        assert np.mean(dots > 0) >= 0.999, f"{part.name}: vertex normals against their faces"
        assert np.sum(area[:, None] * dots) / (3 * area.sum()) > 0.95, f"{part.name}: normals far off the faces"


@pytest.mark.parametrize("item_id", ITEM_IDS)
def test_uvs_and_textures(items, item_id):
    for part in items[item_id].parts:
        uv = part.uv
        assert uv.shape == (len(part.vertices), 2) and np.all(np.isfinite(uv))
        assert uv.min() >= 0.0 and uv.max() <= 1.0, part.name
        tex = part.texture
        assert tex.shape == (TEXTURE_SIZE, TEXTURE_SIZE, 3) and tex.dtype == np.uint8, part.name
        assert all(0.0 <= c <= 1.0 for c in part.base_color)
        # print must not be mirrored: seen from outside, each triangle keeps its winding in the texture
        t = uv[part.faces]
        signed = ((t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1])
                  - (t[:, 2, 0] - t[:, 0, 0]) * (t[:, 1, 1] - t[:, 0, 1]))
        assert -signed[signed < 0].sum() <= 1e-6 * np.abs(signed).sum(), f"{part.name}: mirrored UVs"


@pytest.mark.parametrize("item_id", ITEM_IDS)
def test_size_and_centre(items, item_id):
    kind, params = DEFAULT_ITEMS[item_id]
    item = items[item_id]
    lo, hi = item.bounds
    np.testing.assert_allclose(hi - lo, expected_size(kind, params), atol=1e-3)
    np.testing.assert_allclose((lo + hi) / 2, 0.0, atol=1e-9)
    assert item.triangles < 6000
    assert item.description


def test_texture_differs_between_items(items):
    textures = [items[i].parts[0].texture for i in ITEM_IDS]
    assert all(not np.array_equal(a, b) for a, b in zip(textures, textures[1:]))


@pytest.mark.parametrize("kind", sorted(GENERATORS))
def test_deterministic_per_seed(kind):
    a, b, c = generate(kind, {}, 11), generate(kind, {}, 11), generate(kind, {}, 12)
    for pa, pb, pc in zip(a.parts, b.parts, c.parts):
        for field in ("vertices", "faces", "normals", "uv", "texture"):
            assert np.array_equal(getattr(pa, field), getattr(pb, field)), f"{kind}.{pa.name}.{field}"
        assert np.array_equal(pa.vertices, pc.vertices)        # the seed changes the print, not the shape
        assert not np.array_equal(pa.texture, pc.texture), f"{kind}.{pa.name}: texture ignores the seed"
    assert a.convex == b.convex and a.description == b.description


def test_blister_bubble_sits_on_card_front(items):
    params = DEFAULT_ITEMS["blister_card"][1]
    parts = {p.name: p for p in items["blister_card"].parts}
    card, bubble = parts["blister_card"], parts["blister_bubble"]
    assert bubble.material_class == 5 and card.material_class is None
    assert bubble.opacity < 1.0
    c_lo, c_hi = card.vertices.min(axis=0), card.vertices.max(axis=0)
    b_lo, b_hi = bubble.vertices.min(axis=0), bubble.vertices.max(axis=0)
    front = c_lo[1]                                               # the card's front face is its -y side
    assert front <= b_hi[1] <= front + 0.5 * params["card_thickness"] + 1e-9   # back of the bubble on that face
    assert b_lo[1] == pytest.approx(front - params["bubble_depth"], abs=1e-4)
    assert np.all(b_lo[[0, 2]] > c_lo[[0, 2]]) and np.all(b_hi[[0, 2]] < c_hi[[0, 2]])   # within the card
    np.testing.assert_allclose(b_hi[[0, 2]] - b_lo[[0, 2]], [params["bubble_width"], params["bubble_height"]],
                               atol=1e-3)


@pytest.mark.parametrize("item_id,end", [("bottle_water", 1), ("tube_toothpaste", 0)])   # the tube stands on its cap
def test_caps_are_separate_parts_at_the_end(items, item_id, end):
    body, cap = items[item_id].parts
    assert (body.name, cap.name) == (f"{item_id.split('_')[0]}_body", f"{item_id.split('_')[0]}_cap")
    assert not np.array_equal(body.texture, cap.texture)
    assert cap.vertices[:, 2].max() - cap.vertices[:, 2].min() < 0.25 * np.ptp(body.vertices[:, 2])
    assert items[item_id].bounds[end, 2] == (cap.vertices[:, 2].max() if end else cap.vertices[:, 2].min())


def coincident_normal_spread(part) -> np.ndarray:
    """For every vertex, the largest angle (deg) between its normal and another vertex's at the same position."""
    keys = np.unique(np.round(part.vertices * 1e9).astype(np.int64), axis=0, return_inverse=True)[1].ravel()
    ref = np.zeros((keys.max() + 1, 3))
    ref[keys] = part.normals
    cos = np.einsum("ij,ij->i", part.normals, ref[keys])
    return np.degrees(np.arccos(np.clip(cos, -1, 1)))


@pytest.mark.parametrize("item_id", ["carton_small", "can_soda"])
def test_rounded_items_shade_smooth_across_seams(items, item_id):
    """UV seams split vertices but must not split normals: everything is rounded, so no edge looks sharp."""
    assert coincident_normal_spread(items[item_id].parts[0]).max() < 0.01


def test_creases_split_normals(items):
    cap = {p.name: p for p in items["bottle_water"].parts}["bottle_cap"]
    assert coincident_normal_spread(cap).max() > 60          # the cap's bottom edge is a sharp 90 degree edge


@pytest.mark.parametrize("item_id", ITEM_IDS)
def test_convex_flag_is_honest(items, item_id):
    kind = DEFAULT_ITEMS[item_id][0]
    item = items[item_id]
    if kind in ("carton", "can"):
        assert item.convex
    if item.convex:
        mesh = union(item)
        volume = sum(welded(p).volume for p in item.parts)
        assert mesh.convex_hull.volume <= 1.05 * volume


def test_unknown_kind_names_it():
    with pytest.raises(ValueError, match=r"'crate'.*known: .*carton"):
        generate("crate", {}, 0)


def test_unknown_parameter_names_it():
    with pytest.raises(ValueError, match=r"generator 'carton': unknown parameter 'foo'; known: size, bevel"):
        generate("carton", {"size": (0.1, 0.1, 0.1), "foo": 1}, 0)


@pytest.mark.parametrize("kind,params,name", [
    ("carton", {"size": (0.1, 0.1)}, "size"),
    ("carton", {"size": "big"}, "size"),
    ("can", {"radius": -0.03}, "radius"),
    ("tube", {"length": float("nan")}, "length"),
    ("carton", {"size": (0.1, 0.1, 0.01), "bevel": 0.006}, "bevel"),
    ("can", {"radius": 0.03, "rim_radius": 0.03}, "rim_radius"),
    ("bottle", {"neck_radius": 0.03}, "neck_radius"),
    ("blister", {"bubble_width": 0.2}, "bubble_width"),
])
def test_bad_values_name_the_parameter(kind, params, name):
    with pytest.raises(ValueError, match=rf"generator '{kind}': parameter '{name}'"):
        generate(kind, params, 0)


def test_params_accept_lists_and_numpy_numbers():
    a = generate("carton", {"size": [0.1, 0.08, 0.06], "bevel": np.float32(0.002)}, 3)
    b = generate("carton", {"size": (0.1, 0.08, 0.06), "bevel": 0.002}, 3)
    assert np.allclose(a.parts[0].vertices, b.parts[0].vertices, atol=1e-9)
