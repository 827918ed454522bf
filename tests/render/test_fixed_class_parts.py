"""An item's part with its own fixed material class (the bundled blister card's clear bubble) is an instance of
its own, so every instance has the one material class scene.json lists (what gtcheck and loaders assume)."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from datagen.recipe.distributions import Constant
from datagen.run.local import run_local
from datagen.scene_dir.writer import scene_dir

from helpers import GTCHECK, tiny_recipe


def test_blister_bubble_is_its_own_hard_plastic_instance(backend, catalog, tmp_path):
    tiny = tiny_recipe().with_overrides(resolution=(96, 96))
    objects = tiny.objects.model_copy(update={"pool": ("blister_card",), "count": Constant(value=3),
                                              "materials": {"diffuse": 1.0}})
    recipe = tiny.model_copy(update={"objects": objects})
    outcomes = run_local(recipe, catalog, 0, [0, 1, 2], tmp_path, {}, progress=False)
    assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    visible = []
    for index in range(3):
        scene = scene_dir(tmp_path, index)
        spec = json.loads((scene / "scene.json").read_text())
        cards = [o for o in spec["objects"] if o["role"] == "item"]
        bubbles = [b for b in spec["barriers"] if b["kind"] == "asset_part"]
        assert len(cards) == 3 and len(bubbles) == 3
        assert {b["item_id"] for b in bubbles} == {c["instance_id"] for c in cards}
        assert all(b["material_class"] == 5 and not b["ignored"] for b in bubbles)
        packaging = {o["instance_id"]: o for o in spec["objects"] if o["role"] == "packaging"}
        assert set(packaging) == {b["instance_id"] for b in bubbles}
        for b in bubbles:     # the bubble rests where its card came to rest
            card = next(c for c in cards if c["instance_id"] == b["item_id"])
            assert packaging[b["instance_id"]]["pose"] == card["pose"]
        view = scene / spec["views"][0]
        instance = np.array(Image.open(view / "instance.png"))
        material = np.array(Image.open(view / "material.png"))
        classes = {o["instance_id"]: o["material_class"] for o in spec["objects"]}
        for i in np.unique(instance):                  # each instance has exactly the class scene.json lists
            if i in classes:
                assert set(np.unique(material[instance == i]).tolist()) == {classes[i]}, (index, i)
        if any(i in packaging for i in np.unique(instance)):
            visible.append(scene)
    assert visible, "no bubble faces the camera in 3 scenes of 3 cards"   # cards also land bubble-down
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK}")
    done = subprocess.run([sys.executable, str(GTCHECK), str(visible[0]), "--no-sgbm"], capture_output=True, text=True)
    assert "SUMMARY PASS" in done.stdout, done.stdout[-3000:]
