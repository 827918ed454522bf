"""Tabletop items in soft film and hard clamshells: packaging geometry, the ground-truth policy, type ratio, seeding."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from datagen.geometry.barriers import barrier_part, packaging_local
from datagen.geometry.objects import object_geometry
from datagen.geometry.packaging import clearance
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import settle
from datagen.recipe.models import parse_recipe
from datagen.run.local import run_local
from datagen.run.pipeline import render_spec
from datagen.scene_dir.imageio import read_png
from datagen.scene_dir.writer import scene_dir

from helpers import GTCHECK, ROOT


def tabletop_recipe(types=None, count=None, max_shell_item=None):
    """scenes/tabletop.yaml at 160x128, 4 spp, optionally with other packaging weights, item counts or the largest
    item a hard shell takes."""
    data = yaml.safe_load((ROOT / "scenes" / "tabletop.yaml").read_text())
    data["camera"]["resolution"] = [160, 128]
    data["render"]["spp"] = 4
    if types is not None:
        data["tabletop"]["packaging"]["types"] = types
    if max_shell_item is not None:
        data["tabletop"]["packaging"].setdefault("hard", {})["max_item_size"] = max_shell_item
    if count is not None:
        data["tabletop"]["count"] = count
    return parse_recipe(data, "tabletop-test")


def settled(recipe, catalog, seed):
    # 8 sub-seeds: shelled round products (cans, jars) roll off the table more often than the recipe's own items
    for attempt in range(8):
        try:
            return settle(sample_scene(recipe, catalog, seed, 0, attempt), recipe.physics, catalog)
        except Exception:   # noqa: BLE001 - an item rolled off: take the next sub-seed, as the pipeline does
            continue
    raise AssertionError(f"no settled scene for seed {seed}")


def table_top(spec) -> float:
    centre, half = spec.objects[0].primitive.boxes[0]
    return centre[2] + half[2]


@pytest.mark.parametrize("kind", ["soft", "hard"])
def test_packaging_clears_the_item_and_the_table_and_is_watertight(kind, catalog):
    recipe = tabletop_recipe(types={kind: 1}, count=3)
    for seed in range(3):
        spec = settled(recipe, catalog, seed)
        assert spec.barriers
        for barrier in spec.barriers:
            item = next(o for o in spec.objects if o.instance_id == barrier.item_id)
            local = packaging_local(barrier, spec, catalog)
            vertices = object_geometry(item, catalog).vertices
            if barrier.kind != "card":
                assert local.is_watertight, f"{barrier.kind} of item {item.asset_id} is not closed"
                gap = np.concatenate([clearance(local.vertices, vertices), clearance(local.triangles_center, vertices)])
                assert gap.min() > 0.0005, f"{barrier.kind} comes within {gap.min() * 1000:.2f} mm of {item.asset_id}"
            world = barrier_part(barrier, spec, catalog).vertices
            assert world[:, 2].min() > table_top(spec) - 1e-4, f"{barrier.kind} reaches into the table"


def test_soft_film_is_ignored_by_depth_and_hard_plastic_is_kept(backend, catalog):
    soft = settled(tabletop_recipe(types={"soft": 1}, count=2), catalog, 1)
    with_film = render_spec(soft, catalog)
    bare = render_spec(soft.model_copy(update={"barriers": ()}), catalog)
    for a, b in zip(with_film.views, bare.views):
        assert np.array_equal(a.gt.depth, b.gt.depth)            # the unwrapped render's depth, exactly
        film = a.gt.packaging == 1
        assert film.sum() > 50 and np.array_equal(a.gt.barrier_mask.astype(bool), film)
        behind = film & (a.gt.depth > 0)
        assert behind.any() and (a.gt.depth_first[behind] < a.gt.depth[behind]).all()
    hard = settled(tabletop_recipe(types={"hard": 1}, count=2), catalog, 1)
    sample = render_spec(hard, catalog)
    shell_ids = {b.instance_id for b in hard.barriers}
    for view in sample.views:
        on_shell = view.gt.packaging == 2
        assert on_shell.sum() > 50 and not view.gt.barrier_mask.any()
        assert np.array_equal(view.gt.depth[on_shell], view.gt.depth_first[on_shell])
        assert set(np.unique(view.gt.instance[on_shell]).tolist()) <= shell_ids
        assert (view.gt.material[on_shell] > 0).all()


def test_packaging_types_follow_the_recipe_ratio(catalog):
    # soft 2 : hard 1; every item may take a shell (larger products fall back to film, a separate rule)
    recipe = tabletop_recipe(max_shell_item=10.0)
    kinds = []
    for index in range(150):
        spec = sample_scene(recipe, catalog, 11, index)
        kinds += [b.kind for b in spec.barriers if b.kind in ("soft_wrap", "hard_shell")]
    n = len(kinds)
    share = kinds.count("soft_wrap") / n
    assert abs(share - 2 / 3) < 3 * np.sqrt(2 / 9 / n), f"soft share {share:.3f} of {n} items"


def test_seeding_reproduces_the_wrap_geometry(catalog):
    recipe = tabletop_recipe(types={"soft": 1}, count=1)
    a, b = (sample_scene(recipe, catalog, 5, 2) for _ in range(2))
    other = sample_scene(recipe, catalog, 6, 2)
    part_a, part_b = barrier_part(a.barriers[0], a, catalog), barrier_part(b.barriers[0], b, catalog)
    assert np.array_equal(part_a.vertices, part_b.vertices) and np.array_equal(part_a.faces, part_b.faces)
    assert a.to_json() == b.to_json()
    assert other.barriers[0].params != a.barriers[0].params


def test_written_tabletop_scene_passes_gtcheck(backend, catalog, tmp_path):
    # 16 spp: gtcheck compares rgb with rgb_nobarrier outside the film (median <= 2 levels), and under the
    # warehouse ceiling 4 spp leaves more noise than that between the two renders
    recipe = tabletop_recipe(types={"soft": 1, "hard": 1}, count=3).with_overrides(spp=16)
    outcome = run_local(recipe, catalog, 2, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error
    scene = scene_dir(tmp_path, 0)
    spec = json.loads((scene / "scene.json").read_text())
    for view in ("left", "right"):
        names = {p.name for p in (scene / view).iterdir()}
        assert {"packaging.png", "rgb_nobarrier.png", "rgb_nopackaging.png", "barrier_mask.png"} <= names
        # rgb_nobarrier leaves out the film only; rgb_nopackaging also the shells: they differ on hard plastic
        hard = read_png(scene / view / "packaging.png") == 2
        no_film = read_png(scene / view / "rgb_nobarrier.png").astype(float)
        bare = read_png(scene / view / "rgb_nopackaging.png").astype(float)
        if hard.sum() > 50:
            assert np.abs(no_film - bare).mean(-1)[hard].mean() > 3 * np.abs(no_film - bare).mean(-1)[~hard].mean()
    packaging_objects = {o["instance_id"] for o in spec["objects"] if o["role"] == "packaging"}
    assert packaging_objects == {b["instance_id"] for b in spec["barriers"] if not b["ignored"]}
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK}")
    done = subprocess.run([sys.executable, str(GTCHECK), str(scene), "--no-sgbm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
