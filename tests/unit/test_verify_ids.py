"""verify's id checks without a renderer: cross-view id agreement on two cameras over an analytic floor split into
two instances, and the re-cast check's pixel sample and comparison against made-up cast values."""
import numpy as np

from datagen.checks.covisible import covisible
from datagen.checks.crossview import CROSSVIEW_AGREE, crossview_problems, id_agreement
from datagen.checks.recast import RECAST_MIN_PIXELS, RECAST_PER_ID, recast_problems, sample_pixels
from datagen.geometry.cameras import intrinsics, look_at, pixel_rays

W, H = 64, 48


def floor_view(eye, width=W, height=H, patches=()):
    """A camera looking straight down at the floor z = 0, whose x < 0 half is instance 1 and x >= 0 instance 2,
    with instances 3, 4, ... inside `patches` ((x0, y0, x1, y1) on the floor)."""
    K = intrinsics(width, height, 50.0)
    w2c = look_at(eye, (eye[0], eye[1], 0.0), up=(0.0, 1.0, 0.0))
    origin, d = pixel_rays(K, w2c, width, height)
    t = -origin[2] / d[:, 2]
    x, y = origin[0] + t * d[:, 0], origin[1] + t * d[:, 1]
    depth = np.full((height, width), eye[2], dtype=np.float32)          # planar z of a floor straight below
    normal = np.zeros((height, width, 3), dtype=np.float32)
    normal[..., 2] = -1.0                                               # up, in a camera looking down
    instance = np.where(x < 0, 1, 2)
    for k, (x0, y0, x1, y1) in enumerate(patches):
        instance = np.where((x >= x0) & (x < x1) & (y >= y0) & (y < y1), 3 + k, instance)
    return {"K": K, "w2c": w2c, "depth": depth, "normal": normal,
            "instance": instance.astype(np.uint16).reshape(height, width)}


def agreement(a, b):
    return id_agreement(covisible(a, b), a["instance"], b["instance"], b["depth"])


def test_ids_of_two_views_agree_and_a_swap_in_one_view_does_not():
    left, right = floor_view((0.02, 0.0, 0.8)), floor_view((0.1, 0.0, 0.8))
    untouched = agreement(left, right)
    assert len(untouched.agree) > 1500 and untouched.share == 1.0
    assert crossview_problems("right", untouched) == []
    swapped = dict(left, instance=np.where(left["instance"] == 1, 2, 1).astype(np.uint16))
    caught = agreement(swapped, right)
    assert caught.share < CROSSVIEW_AGREE
    assert crossview_problems("right", caught)[0].startswith("into right: instance ids agree on 0.0 %")


def test_the_id_edge_is_never_compared():
    left, right = floor_view((0.02, 0.0, 0.8)), floor_view((0.1, 0.0, 0.8))
    pairs = covisible(left, right)
    compared = agreement(left, right)
    assert len(compared.agree) < pairs.same.sum(), "points landing on the 1 / 2 boundary of the other view are skipped"


def test_two_small_instances_swapped_are_caught_where_the_pooled_share_is_not():
    patches = ((0.1, 0.05, 0.14, 0.09), (0.1, -0.09, 0.14, -0.05))    # 4 x 4 cm each: about 10 x 10 pixels
    left, right = (floor_view(eye, 160, 120, patches) for eye in ((0.02, 0.0, 0.8), (0.1, 0.0, 0.8)))
    assert crossview_problems("right", agreement(left, right)) == []
    swap = {3: 4, 4: 3}
    swapped = dict(left, instance=np.vectorize(lambda i: swap.get(i, i))(left["instance"]).astype(np.uint16))
    for problems in (crossview_problems("right", agreement(swapped, right)),
                     crossview_problems("left", agreement(right, swapped))):
        assert len(problems) == 1 and "agree on" not in problems[0], "the pooled share stays above the bar"
        assert "has the same id there on 0.0 % of its" in problems[0]


def test_the_pixel_sample_is_seeded_and_holds_every_id():
    instance = np.zeros((H, W), dtype=np.uint16)
    instance[5, 7] = 9                                    # one pixel of a tiny item
    instance[10:12, 10:12] = 4
    rows, cols = sample_pixels(instance, H, W, scene_index=3, view_index=1)
    again = sample_pixels(instance, H, W, scene_index=3, view_index=1)
    assert np.array_equal(rows, again[0]) and np.array_equal(cols, again[1])
    assert not np.array_equal(rows, sample_pixels(instance, H, W, 3, 2)[0]), "each view draws its own pixels"
    assert RECAST_MIN_PIXELS <= len(rows) <= RECAST_MIN_PIXELS + 3 * RECAST_PER_ID
    assert len(set(zip(rows.tolist(), cols.tolist()))) == len(rows)
    assert (instance[rows, cols] == 9).sum() == 1 and (instance[rows, cols] == 4).sum() == 4


def test_recast_names_what_differs():
    written = {"depth": np.full((H, W), 0.5, np.float32), "instance": np.ones((H, W), np.uint16),
               "semantic": np.full((H, W), 4, np.uint16), "material": np.ones((H, W), np.uint8)}
    rows, cols = sample_pixels(written["instance"], H, W, 0, 0)
    cast = {key: written[key][rows, cols].copy() for key in written}
    assert recast_problems(written, cast, rows, cols) == []
    cast["depth"][:3] += 5e-6                           # float rounding of another variant: allowed
    assert recast_problems(written, cast, rows, cols) == []
    cast["depth"][:3] += 0.01
    cast["semantic"][5] = 7
    problems = recast_problems(written, cast, rows, cols)
    assert problems[0].startswith(f"depth differs at 3 of {len(rows)} re-cast pixels")
    assert problems[1].startswith(f"semantic differs at 1 of {len(rows)} re-cast pixels")
    assert "4 in the file, 7 re-cast" in problems[1]
