"""The render-mesh overlap check (datagen/geometry/overlap.py) on hand-placed scenes with known overlaps, and its
winding-number inside test on an open mesh."""
import numpy as np
import pytest
import trimesh

from datagen.geometry.overlap import FLOOR_ID, component_solids, deepest_overlap, render_overlaps
from datagen.geometry.packaging import hard_shell_meshes
from datagen.geometry.solids import MeshSolid, winding_numbers
from datagen.geometry.transforms import rigid
from datagen.materials.looks import diffuse
from datagen.spec.models import ObjectSpec, Primitive, matrix

from scenes_for_tests import analytic_spec, box, camera, sphere

CAM = [camera((0, 0, 0.8), (0, 0, 0))]


def _tote(instance_id, wall=0.01):
    return ObjectSpec(instance_id=instance_id, asset_id="tote", category="tote", semantic_id=2, material_class=1,
                      role="container", pose=matrix(rigid(None, (0, 0, 0.01))), material=diffuse((0.2, 0.3, 0.5)),
                      primitive=Primitive(type="tote", inner_size=(0.4, 0.3, 0.15), wall_thickness=wall))


def _item(catalog, asset_id, instance_id, pose):
    stored = catalog.stored(asset_id)
    return ObjectSpec(instance_id=instance_id, asset_id=asset_id, category=catalog.item(asset_id).category,
                      semantic_id=catalog.semantic_id(catalog.item(asset_id).category), material_class=1,
                      asset_key=stored.entry.import_key, pose=matrix(pose), material=diffuse((0.8, 0.8, 0.8)))


def test_boxes_resting_apart_do_not_overlap_and_pushed_together_do_by_the_push():
    tote = _tote(9)
    apart = analytic_spec(CAM, [box(1, (0, 0, 0.061), (0.1, 0.1, 0.1)), box(2, (0.1005, 0, 0.061), (0.1, 0.1, 0.1)), tote])
    assert deepest_overlap(apart, None) == 0.0
    pushed = analytic_spec(CAM, [box(1, (0, 0, 0.061), (0.1, 0.1, 0.1)), box(2, (0.095, 0, 0.061), (0.1, 0.1, 0.1)), tote])
    found = render_overlaps(pushed, None)
    assert {(o.source, o.target) for o in found} == {(1, 2), (2, 1)}
    assert all(o.depth == pytest.approx(0.005, abs=1e-9) for o in found)   # a face 5 mm inside the other box


def test_a_ball_sunk_into_the_tote_floor_and_below_the_floor_plane():
    sunk = analytic_spec(CAM, [sphere(1, (0, 0, 0.01 + 0.03 - 0.003), 0.03), _tote(9)])
    found = {(o.source, o.target): o.depth for o in render_overlaps(sunk, None)}
    assert found[(1, 9)] == pytest.approx(0.003, abs=2e-4)   # ball points into the floor slab
    assert found[(9, 1)] == pytest.approx(0.003, abs=2e-4)   # the floor's top face inside the ball
    below = analytic_spec(CAM, [sphere(1, (1.0, 0, 0.02), 0.025)])
    assert {(o.source, o.target): o.depth for o in render_overlaps(below, None)} == {(1, FLOOR_ID): pytest.approx(0.005, abs=2e-4)}


def test_a_thin_wall_cutting_into_an_item_is_measured_from_the_wall_too():
    """Item points inside a 4 mm wall lie at most 2 mm deep, however far the wall cuts in: the wall's own points
    give the cut."""
    cut = analytic_spec(CAM, [box(1, (0.2 + 0.002 - 0.05 + 0.02, 0, 0.08), (0.1, 0.1, 0.1)), _tote(9, wall=0.004)])
    found = {(o.source, o.target): o.depth for o in render_overlaps(cut, None)}
    assert found[(1, 9)] <= 0.002 + 1e-9
    assert found[(9, 1)] > 0.015


def test_a_hard_shell_counts_filled_and_two_apart_boxes_are_not_one_convex_solid():
    item = trimesh.creation.box((0.06, 0.04, 0.02)).vertices
    shell, _ = hard_shell_meshes(item, {"style": "clamshell", "margin": 0.008, "wall": 0.001, "corner_radius": 0.004,
                                        "card_margin": 0.0, "card_thickness": 0.0, "card_gap": 0.0})
    solids = component_solids(np.asarray(shell.triangles))
    assert len(solids) == 1                                  # the inward-facing inner wall is left out
    assert solids[0].deepest(np.array([[0.0, 0.0, 0.0]])) == pytest.approx(0.018, abs=1e-3)   # the hollow's middle
    apart = np.vstack([trimesh.creation.box((0.02,) * 3, rigid(None, (x, 0, 0))).triangles for x in (-0.05, 0.05)])
    assert not MeshSolid(apart).convex
    assert MeshSolid(apart).deepest(np.array([[0.0, 0.0, 0.0]])) == 0.0          # between the two boxes


def test_winding_numbers_see_inside_an_open_mesh():
    sphere_mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    holed = sphere_mesh.triangles[40:]                       # a few faces removed: not watertight any more
    rng = np.random.default_rng(0)
    inside = rng.normal(size=(200, 3)) * 0.01
    outside = rng.normal(size=(200, 3))
    outside = 0.08 * outside / np.linalg.norm(outside, axis=1, keepdims=True)
    assert (winding_numbers(holed, inside) > 0.5).all()
    assert (winding_numbers(holed, outside) < 0.5).all()
    solid = MeshSolid(holed)
    assert not solid.convex
    assert solid.deepest(np.array([[0.0, 0.0, 0.0]])) == pytest.approx(0.05, abs=2e-3)


def test_depth_inside_a_closed_concave_mesh_is_the_distance_to_its_surface():
    """A torus: closed and concave, so depth comes from the nearest face's side (or winding numbers near edges)."""
    torus = trimesh.creation.torus(major_radius=0.05, minor_radius=0.02, major_sections=96, minor_sections=48)
    solid = MeshSolid(np.asarray(torus.triangles))
    assert solid.closed and not solid.convex
    rng = np.random.default_rng(1)
    for point in rng.uniform(-0.075, 0.075, size=(300, 3)) * (1, 1, 0.4):
        core = np.hypot(point[0], point[1])
        analytic = 0.02 - np.hypot(core - 0.05, point[2])     # > 0 inside the tube
        assert solid.deepest(point[None]) == pytest.approx(max(analytic, 0.0), abs=3e-4)


def test_a_ball_in_the_open_mug_is_not_inside_it_and_one_through_its_wall_is(catalog):
    assert not trimesh.Trimesh(catalog.stored("mug").parts[0].vertices, catalog.stored("mug").parts[0].faces).is_watertight
    stored = catalog.stored("mug")
    lo, hi = np.asarray(stored.entry.bounds)
    v = np.vstack([p.vertices for p in stored.parts])
    rim = v[v[:, 2] > hi[2] - 0.004]
    opening = (rim[:, :2].min(axis=0) + rim[:, :2].max(axis=0)) / 2
    mug = _item(catalog, "mug", 1, rigid(None, (0, 0, 0.01 - lo[2])))
    in_cavity = sphere(2, (opening[0], opening[1], 0.01 + (hi[2] - lo[2]) / 2), 0.01)
    assert deepest_overlap(analytic_spec(CAM, [mug, in_cavity, _tote(9)]), catalog) == 0.0
    wall = rim[np.argmax(rim[:, 0])]        # the rim's far side in x, in mug coordinates
    through = sphere(2, (wall[0], wall[1], 0.01 + (hi[2] - lo[2]) / 2), 0.01)
    assert deepest_overlap(analytic_spec(CAM, [mug, through, _tote(9)]), catalog) > 0.002
