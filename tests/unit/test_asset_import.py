"""Importing meshes into the asset library: repair, units, textures, vertex colours, caching, checks, pools."""
import time

import numpy as np
import pytest

from datagen.assets import AssetError, load_catalog
from datagen.assets.entry import ImportOptions
from datagen.assets.importer import import_file
from datagen.assets.storage import load_stored

import asset_fixtures as fx

FAST = ImportOptions(collision_quality="fast")


def unit_normals(part):
    return np.isfinite(part.normals).all() and np.allclose(np.linalg.norm(part.normals, axis=1), 1.0, atol=1e-5)


def test_broken_cube_is_repaired_rescaled_rotated_and_recentred(tmp_path):
    path = fx.broken_cube_obj(tmp_path)
    r = import_file(path, ImportOptions(up="y", collision="hull"), tmp_path / "lib")
    e, stored = r.entry, load_stored(tmp_path / "lib" / "broken_cube")
    assert e.units == "mm"                                       # 40 file units -> 4 cm, not 40 m or 40 cm
    assert np.allclose(e.dimensions, 0.04, atol=1e-9)
    lo, hi = np.asarray(e.bounds)
    assert np.allclose((lo + hi) / 2, 0, atol=1e-12)             # recentred
    t = np.asarray(e.source_to_asset)                            # the recorded transform maps file points exactly
    corner_file = np.array([1020.0, 20.0, -480.0, 1.0])          # file +y is up: it becomes asset +z
    assert np.allclose((t @ corner_file)[:3], [0.02, -0.02, 0.02], atol=1e-12)   # file +z becomes -y (right-handed)
    assert e.repairs["degenerate faces removed"] == 1 and e.repairs["duplicate faces removed"] == 1
    assert e.repairs["NaN or zero-length normals recomputed"] == 2 and e.repairs["non-unit normals normalised"] > 0
    assert e.repairs["faces re-wound"] == 1
    (part,) = stored.parts
    assert len(part.faces) == 12 and unit_normals(part)
    # every normal points out of the cube (winding fixed, normals agree with it)
    assert (np.einsum("ij,ij->i", part.normals, part.vertices) > 0).all()
    tri = part.vertices[part.faces]
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert (np.einsum("ij,ij->i", face_n, tri.mean(axis=1)) > 0).all()
    assert abs(e.mass.volume - 0.04**3) < 1e-9 and e.mass.mass > 0


def test_units_override_and_metre_files(tmp_path):
    path = fx.broken_cube_obj(tmp_path)
    e = import_file(path, ImportOptions(units="cm", collision="hull"), tmp_path / "lib").entry
    assert e.units == "cm" and np.allclose(e.dimensions, 0.4)
    e = import_file(fx.stl_cylinder(tmp_path), ImportOptions(collision="hull"), tmp_path / "lib").entry
    assert e.units == "m" and np.allclose(e.dimensions, (0.06, 0.06, 0.1), atol=1e-3)


def test_two_materials_keep_their_own_textures(tmp_path):
    e = import_file(fx.two_material_plane(tmp_path), FAST, tmp_path / "lib").entry
    assert e.units == "cm" and np.allclose(e.dimensions[:2], (0.2, 0.1))
    assert [p.texture is not None for p in e.parts] == [True, True] and e.flags == ()
    stored = load_stored(tmp_path / "lib" / "plane")
    from PIL import Image
    colours = {p.name: np.asarray(Image.open(f)).reshape(-1, 3).mean(axis=0) for p, f in zip(stored.parts, stored.texture_files)}
    assert colours["red"][0] > 180 and colours["green"][1] > 180      # the path with spaces was followed
    xs = {p.name: p.vertices[:, 0].mean() for p in stored.parts}
    assert xs["red"] < 0 < xs["green"]


def test_vertex_colours_glb_bodies_and_stl(tmp_path):
    lib = tmp_path / "lib"
    ball = import_file(fx.coloured_ply(tmp_path), FAST, lib)
    stored = load_stored(lib / "ball")
    assert ball.entry.parts[0].vertex_colors and stored.parts[0].colors is not None
    top = stored.parts[0].vertices[:, 2] > 1e-9        # the fixture paints z > 0 red, the rest blue
    assert (stored.parts[0].colors[top, 0] > 0.9).all() and (stored.parts[0].colors[~top, 2] > 0.9).all()
    pair = import_file(fx.two_body_glb(tmp_path), ImportOptions(collision="coacd", collision_quality="fast"), lib).entry
    assert len(pair.parts) == 2 and np.allclose(pair.dimensions, (0.15, 0.05, 0.05), atol=1e-6)
    assert pair.collision_hulls >= 2          # two separate bodies do not collide as one hull over the gap
    can = import_file(fx.stl_cylinder(tmp_path), FAST, lib).entry
    assert can.parts[0].texture is None and load_stored(lib / "can").parts[0].uv is None


def test_missing_and_huge_textures(tmp_path):
    lib = tmp_path / "lib"
    e = import_file(fx.missing_texture_obj(tmp_path), FAST, lib).entry
    assert e.parts[0].texture is None and np.allclose(e.parts[0].base_color, (0.2, 0.4, 0.6))
    assert any("not_there.png" in f for f in e.flags)
    e = import_file(fx.huge_texture_obj(tmp_path), ImportOptions(texture_cap=256, collision="hull"), lib).entry
    assert e.parts[0].texture_size == (256, 256) and any("downscaled from 600x600" in f for f in e.flags)


def test_flat_placeholder_texture_gives_way_to_vertex_colours(tmp_path):
    fx.solid_png(tmp_path / "black.png", (0, 0, 0))
    (tmp_path / "scan.mtl").write_text("newmtl occluded\nmap_Kd black.png\n")
    lines = ["mtllib scan.mtl", "v 0 0 0 0.9 0.8 0.7", "v 0.1 0 0 0.9 0.8 0.7", "v 0 0.1 0 0.9 0.8 0.7",
             "v 0 0 0.1 0.9 0.8 0.7", "vt 0 0", "vt 1 0", "vt 0 1", "usemtl occluded",
             "f 1/1 3/3 2/2", "f 1/1 2/2 4/3", "f 1/1 4/3 3/3", "f 2/2 3/3 4/3"]
    (tmp_path / "cloth.obj").write_text("\n".join(lines) + "\n")
    e = import_file(tmp_path / "cloth.obj", FAST, tmp_path / "lib").entry
    part = load_stored(tmp_path / "lib" / "cloth").parts[0]
    assert e.parts[0].texture is None and e.parts[0].vertex_colors and any("flat colour" in f for f in e.flags)
    assert np.allclose(part.colors, (0.9, 0.8, 0.7))


def test_open_non_manifold_surface_imports(tmp_path):
    e = import_file(fx.open_nonmanifold_obj(tmp_path), FAST, tmp_path / "lib").entry
    assert e.repairs["non-manifold edges"] == 1 and e.repairs["boundary edges"] >= 4
    assert e.collision_hulls >= 1 and e.mass.mass > 0


def test_reimport_is_cached_and_deterministic(tmp_path):
    path = fx.two_material_plane(tmp_path)
    first = import_file(path, FAST, tmp_path / "a")
    t0 = time.perf_counter()
    again = import_file(path, FAST, tmp_path / "a")
    assert again.status == "unchanged" and time.perf_counter() - t0 < 0.5
    other = import_file(path, FAST, tmp_path / "b")      # another library: the same bytes come out
    assert other.status == "imported" and other.entry == first.entry
    for name in ("render.npz", "collision.npz", "textures/part0.png"):
        assert (tmp_path / "a" / "plane" / name).read_bytes() == (tmp_path / "b" / "plane" / name).read_bytes()
    changed = import_file(path, ImportOptions(collision_quality="fast", category="sign"), tmp_path / "a")
    assert changed.status == "imported" and changed.entry.category == "sign"


def test_recipes_pick_library_assets_by_id_category_and_tag(tmp_path):
    lib = tmp_path / "lib"
    import_file(fx.stl_cylinder(tmp_path), ImportOptions(collision="hull", category="tin", tags=("metal",)), lib)
    catalog = load_catalog(lib)
    assert catalog.resolve_pool(("can",)) == ("can",)
    assert catalog.resolve_pool(("category:tin",)) == ("can",) == catalog.resolve_pool(("tag:metal",))
    assert "tin" in catalog.semantic_classes().values()
    with pytest.raises(AssetError, match=r"objects.pool\[0\]: no asset matches 'tag:nothing'"):
        catalog.resolve_pool(("tag:nothing",))


