"""Decomposed collision models: concave items hold what falls into them, and nothing sinks into anything."""
import numpy as np
import pytest

from datagen.geometry.transforms import rigid
from datagen.materials.looks import diffuse
from datagen.physics.settle import SceneRejected, max_penetration, settle
from datagen.spec.models import ObjectSpec, Primitive, matrix

from helpers import tiny_recipe
from scenes_for_tests import analytic_spec, camera


def _tote(instance_id):
    return ObjectSpec(instance_id=instance_id, asset_id="tote", category="tote", semantic_id=2, material_class=1,
                      role="container", pose=matrix(rigid(None, (0, 0, 0.01))), material=diffuse((0.2, 0.3, 0.5)),
                      primitive=Primitive(type="tote", inner_size=(0.4, 0.3, 0.15), wall_thickness=0.01))


def _mug_and_ball(catalog, ball_radius=0.015):
    """The bundled mug standing upright on the tote floor, and a ball released above the middle of its opening."""
    stored = catalog.stored("mug")
    lo, hi = np.asarray(stored.entry.bounds)
    v = np.vstack([p.vertices for p in stored.parts])
    rim = v[v[:, 2] > hi[2] - 0.004]
    opening = (rim[:, :2].min(axis=0) + rim[:, :2].max(axis=0)) / 2     # the rim ring's centre, not the handle's
    mug = ObjectSpec(instance_id=1, asset_id="mug", category="mug", semantic_id=catalog.semantic_id("mug"),
                     material_class=1, asset_key=stored.entry.import_key, pose=matrix(rigid(None, (0, 0, 0.01 - lo[2]))),
                     material=diffuse((0.8, 0.8, 0.8)))
    release = (opening[0], opening[1], 0.01 + (hi[2] - lo[2]) + ball_radius + 0.01)
    ball = ObjectSpec(instance_id=2, asset_id="sphere", category="ball", semantic_id=catalog.semantic_id("ball"),
                      material_class=1, pose=matrix(rigid(None, release)), material=diffuse((0.8, 0.1, 0.1)),
                      primitive=Primitive(type="sphere", radius=ball_radius))
    return mug, ball, 0.01 + (hi[2] - lo[2])


def test_ball_falls_into_the_mug_instead_of_resting_on_its_hull(catalog):
    mug, ball, rim_z = _mug_and_ball(catalog)
    assert catalog.stored("mug").entry.collision_hulls > 1
    spec = analytic_spec([camera((0, 0, 0.8), (0, 0, 0))], objects=[mug, ball, _tote(3)])
    settled = settle(spec, tiny_recipe().physics, catalog)
    ball_z = np.asarray(next(o for o in settled.objects if o.instance_id == 2).pose)[2, 3]
    # on the convex hull it would rest at rim_z + r; inside, its centre is well below the rim
    assert ball_z < rim_z - 0.02, (ball_z, rim_z)
    assert max_penetration(settled, catalog) < 0.003


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_settled_bundled_items_do_not_sink_into_each_other(catalog, seed):
    from datagen.layouts.scene import sample_scene

    recipe = tiny_recipe()
    recipe = recipe.model_copy(update={"objects": recipe.objects.model_copy(update={"pool": ("origin:bundled",)})})
    for attempt in range(recipe.max_attempts):   # as the pipeline does: a rejected layout is retried
        try:
            spec = settle(sample_scene(recipe, catalog, seed, 0, attempt), recipe.physics, catalog)
            break
        except SceneRejected:
            continue
    else:
        pytest.fail(f"no attempt of seed {seed} settled inside the tote")
    assert max_penetration(spec, catalog) < 0.003
    # PyBullet collides reduced hulls (inside the full ones): the full hulls must not sink into the tote floor either
    from datagen.geometry.transforms import apply

    tote = next(o for o in spec.objects if o.role == "container")
    floor_z = np.asarray(tote.pose)[2, 3]       # the tote's origin is its inner floor's top face
    for obj in spec.items():
        full = np.vstack(catalog.stored(obj.asset_id).hulls) * obj.scale
        assert apply(np.asarray(obj.pose), full)[:, 2].min() > floor_z - 0.003, obj.asset_id


def test_reduced_hull_keeps_extreme_points_within_a_small_fraction_of_the_size():
    import trimesh

    from datagen.assets.collision import reduced_hull

    rng = np.random.default_rng(0)
    directions = rng.normal(size=(4000, 3))
    points = directions / np.linalg.norm(directions, axis=1, keepdims=True) * (0.05, 0.03, 0.01)   # a 10 cm ellipsoid
    full = trimesh.convex.convex_hull(points)
    reduced = reduced_hull(full.vertices, 128)
    assert 4 <= len(reduced) <= 128 < len(full.vertices)
    assert {tuple(v) for v in reduced} <= {tuple(v) for v in full.vertices}   # original points: inside the hull
    hull = trimesh.convex.convex_hull(reduced)
    beyond = ((full.vertices[:, None] - hull.triangles[None, :, 0]) * hull.face_normals[None]).sum(-1).max(axis=1)
    size = np.ptp(full.vertices, axis=0).max()
    assert 0 < beyond.max() < 0.025 * size, beyond.max() / size   # 2.2 % here; 32 vertices would give about 5 %
    assert np.array_equal(reduced_hull(full.vertices, 128), reduced)    # deterministic



def test_an_item_dropped_beside_the_tote_rejects_the_attempt_while_it_falls(catalog):
    from scenes_for_tests import sphere

    inside, beside = sphere(1, (0.0, 0.0, 0.05), 0.02), sphere(2, (0.45, 0.0, 0.1), 0.02)
    spec = analytic_spec([camera((0, 0, 0.8), (0, 0, 0))], objects=[inside, beside, _tote(3)])
    cfg = tiny_recipe().physics
    with pytest.raises(SceneRejected, match=r"items \[2\] fell out of the tote"):
        settle(spec, cfg, catalog)
    # the same ball inside the tote settles: the watch names only items beyond the walls
    inside_too = sphere(2, (0.1, 0.0, 0.1), 0.02)
    settle(analytic_spec([camera((0, 0, 0.8), (0, 0, 0))], objects=[inside, inside_too, _tote(3)]), cfg, catalog)


def test_a_mesh_shape_leaves_no_python_memory_behind():
    """PyBullet's createCollisionShape keeps references to the vertex lists it is given (~150 B a vertex, for
    good); _mesh_shape hands them back, so a worker's memory does not grow with every item it settles. The shape
    is still the hull of the vertices."""
    import tracemalloc

    import pybullet as p

    from datagen.physics.settle import _mesh_shape, direct_client

    vertices = np.random.default_rng(0).normal(size=(60, 3)) * 0.05
    client = direct_client()
    try:
        body = p.createMultiBody(1.0, _mesh_shape(vertices, client), physicsClientId=client)
        lo, hi = (np.asarray(v) for v in p.getAABB(body, physicsClientId=client))
        for _ in range(10):
            _mesh_shape(vertices, client)
        tracemalloc.start()
        for _ in range(200):
            _mesh_shape(vertices, client)
        grown = tracemalloc.get_traced_memory()[0]
        tracemalloc.stop()
    finally:
        p.disconnect(client)
    assert np.all(lo <= vertices.min(axis=0)) and np.all(hi >= vertices.max(axis=0))
    assert np.all(hi - lo < np.ptp(vertices, axis=0) + 0.05)
    assert grown < 200 * 60 * 10, grown     # leaked, 200 shapes held ~1.8 MB
