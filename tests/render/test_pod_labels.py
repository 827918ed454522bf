"""A bin label's barcode reads in a rendered image, and the label keeps the shelf's ids in the masks."""
import numpy as np
import yaml

from datagen.layouts.scene import sample_scene
from datagen.recipe.models import parse_recipe
from datagen.run.pipeline import render_spec

from helpers import ROOT
from scenes_for_tests import camera


def close_up_of_a_label(catalog):
    """One empty, unbanded compartment, and a camera 5 cm in front of its label's barcode, looking at it."""
    data = yaml.safe_load((ROOT / "scenes" / "shelf.yaml").read_text())
    data["shelf"]["bins"].update(bays=1, rows=1, label_width=0.06)
    data["shelf"]["bands"]["count"] = 0
    data["shelf"]["empty_probability"] = 1.0
    data["render"]["spp"] = 16
    spec = sample_scene(parse_recipe(data, "label-test"), catalog, 5, 0)
    label = next(o for o in spec.objects if o.asset_id == "bin_label")
    params, width = label.material.texture.params, label.primitive.size[0]
    quiet = 0.05                                   # the label's margin left of its barcode (pod_textures.py)
    middle = quiet + params["barcode_share"] * (1 - 2 * quiet) / 2
    centre = np.asarray(label.pose)[:3, 3] + [(middle - 0.5) * width, 0.0, 0.0]
    cam = camera(centre + [0.0, -0.05, 0.0], centre, width=320, height=96, up=(0.0, 0.0, 1.0))
    return spec.model_copy(update={"cameras": (cam,), "views": ("cam0",)}), label


def bars_along(row: np.ndarray) -> int:
    """Dark runs along a row of luminance, with hysteresis around its mid level."""
    lo, hi = np.percentile(row, 10), np.percentile(row, 90)
    dark, runs = False, 0
    for value in row:
        if not dark and value < lo + 0.35 * (hi - lo):
            dark, runs = True, runs + 1
        elif dark and value > lo + 0.65 * (hi - lo):
            dark = False
    return runs


def test_a_labels_barcode_shows_and_its_masks_are_the_shelfs(backend, catalog):
    spec, label = close_up_of_a_label(catalog)
    view = render_spec(spec, catalog).views[0]
    mask = view.gt.instance == label.instance_id
    assert mask.mean() > 0.2, "the label fills the close-up"
    assert (view.gt.semantic[mask] == label.semantic_id).all() and (view.gt.material[mask] == 1).all()
    assert label.semantic_id == spec.objects[0].semantic_id, "a label is part of the shelf's class"
    # the barcode spans the middle of the view: its middle row crosses the 30 bars of an EAN-13 code
    rows, _ = np.nonzero(mask)
    luminance = view.rgb @ np.array([0.2126, 0.7152, 0.0722])
    middle = luminance[(rows.min() + rows.max()) // 2]
    assert 26 <= bars_along(middle) <= 32, f"{bars_along(middle)} bars seen along the barcode"
    # depth on the label is the planar distance to its face: 5 cm less half the label's thickness
    assert np.allclose(view.gt.depth[mask], 0.05 - label.primitive.size[1] / 2, atol=2e-4)
