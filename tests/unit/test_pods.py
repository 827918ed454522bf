"""Pods and bands from layout sampling alone (no render): palette colours, labels on every lip, band stretch at
constant volume, and bands that never cut an item."""
import math

import numpy as np
import pytest
import trimesh

from datagen.geometry.band_drape import drape_bands, item_mesh
from datagen.geometry.barriers import band_part
from datagen.layouts.bands import stretched
from datagen.layouts.scene import sample_scene
from datagen.materials.pod_palette import PALETTE, in_palette
from datagen.materials.pod_textures import ean13_digits, ean13_modules
from datagen.recipe.models import load_recipe
from datagen.spec.models import matrix

from helpers import ROOT

SCENES = 20


@pytest.fixture(scope="module")
def shelf_specs(catalog):
    recipe = load_recipe(ROOT / "scenes" / "shelf.yaml")
    return [sample_scene(recipe, catalog, 11, i) for i in range(SCENES)]


@pytest.fixture(scope="module")
def kiva_specs(catalog):
    recipe = load_recipe(ROOT / "scenes" / "shelf_kiva.yaml")
    return [sample_scene(recipe, catalog, 11, i) for i in range(2)]


def test_palette_names_real_colours():
    assert len({c.name for c in PALETTE}) == len(PALETTE)
    assert all(c.name.startswith("RAL ") and all(0 <= v <= 255 for v in c.srgb) for c in PALETTE)
    assert {"fabric", "hard", "frame"} <= {u for c in PALETTE for u in c.uses}


def _bins_colour(spec, container):
    """The drawn sRGB colour and kind of the object enclosing a compartment."""
    material = next(o for o in spec.objects if o.instance_id == container.object_id).material
    return tuple(material.texture.params["colours"][0]), material.variant


def test_every_compartment_takes_one_palette_colour(shelf_specs, kiva_specs):
    kinds = set()
    for spec in shelf_specs + kiva_specs:
        colours = {_bins_colour(spec, c) for c in spec.containers}
        assert len(colours) == 1, "the bins of one pod share one colour"
        (colour, kind), = colours
        kinds.add(kind)
        found = in_palette(colour, kind)
        assert found is not None, f"{colour} ({kind}) is not a palette colour"
        bins = next(o for o in spec.objects if o.instance_id == spec.containers[0].object_id)
        assert bins.material.texture.params["palette"] == found.name
    assert kinds == {"fabric", "hard"}
    assert in_palette((0.8, 0.6, 0.9), "fabric") is None          # lilac is not a pod colour


def test_every_compartment_has_a_label_with_a_valid_barcode_on_its_lip(shelf_specs, kiva_specs):
    for spec in shelf_specs + kiva_specs:
        labels = [o for o in spec.objects if o.asset_id == "bin_label"]
        assert len(labels) == len(spec.containers)
        shelf_class = spec.objects[0].semantic_id
        for label, container in zip(labels, spec.containers):
            assert label.semantic_id == shelf_class and label.role == "container"
            x, y, z = np.asarray(label.pose)[:3, 3]
            w, t, h = label.primitive.size
            assert container.lo[0] <= x - w / 2 and x + w / 2 <= container.hi[0]
            assert z + h / 2 <= container.lo[2] + 0.07 and z - h / 2 >= container.lo[2] - 0.05   # on the lip
            assert y + t / 2 <= container.lo[1] + 0.02      # on the lip's front (a Kiva board stands 11 mm back)
            code = label.material.texture.params["code"]
            digits = ean13_digits(code)
            assert len(digits) == 13 and ean13_modules(digits).sum() > 20


def test_ean13_matches_a_published_code():
    assert ean13_digits("400638133393") == "4006381333931"     # GS1's worked example
    modules = ean13_modules("4006381333931")
    assert len(modules) == 95 and modules[:3].tolist() == [True, False, True]


def test_stretch_narrows_and_thins_at_constant_volume(shelf_specs):
    w, t = stretched(0.03, 0.002, 2.0)
    assert w < 0.03 and t < 0.002 and math.isclose(w * t * 2.0, 0.03 * 0.002)
    bands = [b.params for s in shelf_specs for b in s.barriers if b.kind == "elastic_band"]
    assert len(bands) > 50
    for p in bands:
        length = abs(p["end"][0] - p["start"][0])
        assert p["stretch"] > 1 and p["width"] < p["relaxed_width"] and p["thickness"] < p["relaxed_thickness"]
        assert math.isclose(p["width"] * p["thickness"] * length,
                            p["relaxed_width"] * p["relaxed_thickness"] * p["relaxed_length"], rel_tol=1e-9)
        assert math.isclose(p["width"] / p["relaxed_width"], p["thickness"] / p["relaxed_thickness"])
    families = {b.material.family for s in shelf_specs for b in s.barriers if b.kind == "elastic_band"}
    assert families == {"elastic_translucent", "elastic_opaque"}


def crosses(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Per point, whether a ray from it towards +y meets any of the triangles (Moller-Trumbore, vectorised)."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = b - a, c - a
    d = np.array([0.0, 1.0, 0.0])
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-15
    e1, e2, a, p, det = e1[ok], e2[ok], a[ok], p[ok], det[ok]
    s = points[:, None, :] - a[None]
    u = np.einsum("nij,ij->ni", s, p) / det
    q = np.cross(s, e1[None])
    v = (q @ d) / det
    t = np.einsum("nij,ij->ni", q, e2) / det
    return ((u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)).any(axis=1)


def surface_points(meshes, spacing=0.003):
    """Each mesh's vertices and random points over its surface, about one per spacing^2."""
    return [np.vstack([m.vertices, trimesh.sample.sample_surface(m, max(200, int(m.area / spacing**2)), seed=3)[0]])
            for m in meshes]


def cut_points(band, clouds):
    """Item surface points on the camera side of a band within its footprint: a ray from each towards +y (into the
    shelf) that meets the band means the band passes behind that point, through the item."""
    part = band_part(band.params)
    triangles = part.vertices[part.faces]
    lo, hi = part.vertices.min(axis=0), part.vertices.max(axis=0)
    hits = 0
    for points in clouds:
        near = (points[:, 0] >= lo[0]) & (points[:, 0] <= hi[0]) & (points[:, 2] >= lo[2]) & (points[:, 2] <= hi[2])
        if near.any():
            hits += int(crosses(points[near], triangles).sum())
    return hits


def _pushed_forward(spec, catalog):
    """The spec with every item of the banded compartments moved to the front, through its bands' plane."""
    banded = {b.container_id: b for b in spec.barriers if b.kind == "elastic_band"}
    objects = []
    for o in spec.objects:
        if o.role == "item" and o.container_id in banded:
            pose = np.asarray(o.pose, dtype=np.float64).copy()
            front = item_mesh(o, catalog).bounds[0][1]
            pose[1, 3] += banded[o.container_id].params["start"][1] - front - 0.01     # 1 cm past the band
            o = o.model_copy(update={"pose": matrix(pose)})
        objects.append(o)
    return spec.model_copy(update={"objects": tuple(objects)})


def test_bands_never_cut_an_item(shelf_specs, catalog):
    draped, cut_before = 0, 0
    for spec in shelf_specs[:3]:
        clouds = surface_points([item_mesh(o, catalog) for o in spec.objects if o.role == "item"])
        bands = [b for b in spec.barriers if b.kind == "elastic_band"]
        assert sum(cut_points(b, clouds) for b in bands) == 0
        pushed = _pushed_forward(spec, catalog)
        undraped = tuple(b.model_copy(update={"params": dict(b.params, contacts=[])}) for b in pushed.barriers)
        clouds = surface_points([item_mesh(o, catalog) for o in pushed.objects if o.role == "item"])
        bands = [b for b in drape_bands(undraped, pushed.objects, catalog) if b.kind == "elastic_band"]
        assert sum(cut_points(b, clouds) for b in bands) == 0
        cut_before += sum(cut_points(b, clouds) for b in undraped if b.kind == "elastic_band")
        draped += sum(bool(b.params["contacts"]) for b in bands)
    assert draped >= 3, "items pushed through the band plane bulge some bands"
    assert cut_before > 0, "undraped, those bands would have cut the items (the check sees a cut)"
