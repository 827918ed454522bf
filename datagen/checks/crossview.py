"""Instance ids across views: a pixel's id must be the id at the pixel where its 3-D point (its depth through the
cameras of scene.json) lands in another view that sees the same surface there. Per-view checks cannot see two
ids swapped in one view's instance.png when the two share class and material (a shelf's two parts); this can."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.checks.covisible import Covisible

# co-visible for ids: closer than the depth check's 2 %, so a thin item lying on the floor, seen in the other
# view where the floor point is hidden, is never compared with the floor
ID_SAME_SURFACE_M = 0.002
ID_SAME_SURFACE_REL = 0.005
# measured on untouched shelf, shelf_kiva, tabletop and tote_mvs renders (docs/testing.md): every ordered pair of
# views agreed on 100 % of its compared pixels, every instance too; comparing the nearest pixel under the 2 %
# rule alone gave >= 99.5 % per pair and >= 95.2 % per instance, so the bars below leave room for id edges the
# filters might let through on other geometry, while a swap drops the swapped instances to about 0 %
CROSSVIEW_AGREE = 0.99              # share of a view pair's compared pixels whose ids agree
CROSSVIEW_INSTANCE_AGREE = 0.9      # the same per instance of the first view: catches a swap of two small items
CROSSVIEW_MIN_PIXELS = 20           # compared pixels an instance needs before it is judged (a pair: 10x that)


@dataclass(frozen=True)
class IdAgreement:
    """The compared pixels of a view pair: view i's instance id of each and whether view j's id there is the same."""
    ids: np.ndarray
    agree: np.ndarray

    @property
    def share(self) -> float:
        return float(self.agree.mean()) if len(self.agree) else 1.0


def id_agreement(pairs: Covisible, instance_i: np.ndarray, instance_j: np.ndarray, depth_j: np.ndarray) -> IdAgreement:
    """Compare ids where view j sees view i's surface (pairs.same), its depth agrees within the id tolerance and
    the 2x2 pixels of j around the point hold one id, so an id edge (two touching parts) is never compared."""
    h, w = depth_j.shape
    x0 = np.clip(np.floor(pairs.x).astype(int), 0, w - 2)
    y0 = np.clip(np.floor(pairs.y).astype(int), 0, h - 2)
    around = np.stack([instance_j[y0, x0], instance_j[y0, x0 + 1], instance_j[y0 + 1, x0], instance_j[y0 + 1, x0 + 1]])
    close = np.abs(pairs.zj - pairs.z) < np.maximum(ID_SAME_SURFACE_M, ID_SAME_SURFACE_REL * pairs.z)
    compared = pairs.same & close & (around == around[0]).all(0)
    ids = instance_i[pairs.v, pairs.u][compared]
    return IdAgreement(ids, ids == around[0][compared])


def crossview_problems(other: str, agreement: IdAgreement) -> list[str]:
    """Messages for view i against view `other`: the pooled share below CROSSVIEW_AGREE, else the worst instance
    below CROSSVIEW_INSTANCE_AGREE."""
    n = len(agreement.agree)
    if n >= 10 * CROSSVIEW_MIN_PIXELS and agreement.share < CROSSVIEW_AGREE:
        return [f"into {other}: instance ids agree on {100 * agreement.share:.1f} % of {n} co-visible pixels "
                f"(< {100 * CROSSVIEW_AGREE:.0f} %)"]
    worst = None
    for iid in np.unique(agreement.ids):
        own = agreement.agree[agreement.ids == iid]
        if len(own) >= CROSSVIEW_MIN_PIXELS and own.mean() < CROSSVIEW_INSTANCE_AGREE:
            if worst is None or own.mean() < worst[1]:
                worst = (int(iid), float(own.mean()), len(own))
    if worst is None:
        return []
    iid, share, count = worst
    return [f"into {other}: instance {iid} has the same id there on {100 * share:.1f} % of its {count} co-visible "
            f"pixels (< {100 * CROSSVIEW_INSTANCE_AGREE:.0f} %)"]
