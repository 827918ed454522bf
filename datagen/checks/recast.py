"""The re-cast check: a seeded sample of each view's pixels cast again against the scene rebuilt from scene.json
must give the written depth, instance, semantic and material values. It ties the files to the geometry, which
no check of the files among themselves can (two shelf parts' ids swapped in one instance.png keep every per-view
rule). The caster comes from the renderer (render/recast.py) through the caller: checks/ never imports it."""
from __future__ import annotations

import numpy as np

RECAST_SHARE = 0.005        # of each view's pixels, drawn uniformly
RECAST_MIN_PIXELS = 256     # at least this many (or all): 0.5 % of a 64x48 test view is 15 pixels
RECAST_PER_ID = 4           # and this many of each id the written instance.png shows: a uniform sample misses
                            # small items, and a swapped id is caught only where a drawn pixel holds it
RECAST_DEPTH_TOL = 1e-5     # m: the same variant re-casts the written float32 depth exactly; another variant
                            # differed by <= 3.6e-7 m (scalar vs LLVM, docs/testing.md); test_groundtruth's bar
RECAST_SEED = 23            # with the scene index and the view's index: the same pixels on every run
LABELS = ("instance", "semantic", "material")


def sample_pixels(instance: np.ndarray | None, height: int, width: int, scene_index: int, view_index: int):
    """(rows, cols) of the pixels to re-cast: RECAST_SHARE of the view (at least RECAST_MIN_PIXELS) plus up to
    RECAST_PER_ID pixels of each id in the written instance mask, seeded by scene and view, no pixel twice."""
    rng = np.random.default_rng([RECAST_SEED, scene_index, view_index])
    total = height * width
    count = min(total, max(int(np.ceil(RECAST_SHARE * total)), RECAST_MIN_PIXELS))
    chosen = [rng.choice(total, count, replace=False)]
    if instance is not None:
        order = np.argsort(instance.ravel(), kind="stable")      # pixels grouped by id, one sort for all ids
        _, starts, counts = np.unique(instance.ravel()[order], return_index=True, return_counts=True)
        for start, n in zip(starts, counts):
            chosen.append(order[start + rng.choice(n, min(RECAST_PER_ID, n), replace=False)])
    picked = np.unique(np.concatenate(chosen))
    return picked // width, picked % width


def recast_problems(written: dict, cast: dict, rows: np.ndarray, cols: np.ndarray) -> list[str]:
    """Messages for one view: the pixels where the written depth (beyond RECAST_DEPTH_TOL) or a label differs from
    the re-cast one. `written`: verify's view dict (arrays H x W, None where unreadable); `cast`: flat arrays."""
    problems = []
    n = len(rows)
    if written.get("depth") is not None:
        dz = np.abs(written["depth"][rows, cols].astype(np.float64) - cast["depth"].astype(np.float64))
        bad = dz > RECAST_DEPTH_TOL
        if bad.any():
            problems.append(f"depth differs at {int(bad.sum())} of {n} re-cast pixels (worst |dz| {dz.max():.4f} m, "
                            f"> {RECAST_DEPTH_TOL} m), first at (row, col) ({rows[bad][0]}, {cols[bad][0]})")
    for key in LABELS:
        if written.get(key) is None:
            continue
        mine, theirs = written[key][rows, cols], cast[key]
        bad = mine != theirs
        if bad.any():
            k = np.nonzero(bad)[0][0]
            problems.append(f"{key} differs at {int(bad.sum())} of {n} re-cast pixels: e.g. (row, col) "
                            f"({rows[k]}, {cols[k]}) is {int(mine[k])} in the file, {int(theirs[k])} re-cast")
    return problems
