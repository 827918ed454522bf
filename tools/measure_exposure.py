"""Exposure of rendered scenes against the issue's bounds: per scene, the reference view's share of clipped
pixels and median luminance of the valid pixels (datagen/checks/exposure.py), with and without barriers, the
metered figures of scene.json, and min / median / max over the scenes.
Usage: python tools/measure_exposure.py OUT [OUT ...]     (OUT: a `datagen render` output folder)
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from datagen.checks.exposure import CLIPPED_MAX, MEDIAN_RANGE, view_exposed
from datagen.scene_dir import schema
from datagen.scene_dir.reader import complete_scenes


def measure(out: Path) -> list[dict]:
    rows = []
    for scene in complete_scenes(out):
        spec = json.loads((scene / schema.SCENE_JSON).read_text())
        view, render = spec["views"][0], spec["render"]
        shown = view_exposed(scene, view)
        row = {"scene": scene.name, "exposure": render["exposure"], "metered": render.get("auto_exposure"),
               "clipped": shown.clipped, "median": shown.median, "within": shown.within}
        if (scene / view / schema.RGB_NOBARRIER).is_file():
            bare = view_exposed(scene, view, schema.RGB_NOBARRIER)
            row.update(clipped_nobarrier=bare.clipped, median_nobarrier=bare.median)
        rows.append(row)
    return rows


def main(outs: list[str]) -> None:
    for out in outs:
        rows = measure(Path(out))
        for r in rows:
            print(f"{out} {r['scene']}: exposure {r['exposure']:.3f}  clipped {100 * r['clipped']:.2f} %  "
                  f"median {r['median']:.3f}  {'ok' if r['within'] else 'OUT'}")
        for key in ("clipped", "median", "clipped_nobarrier", "median_nobarrier"):
            v = np.array([r[key] for r in rows if key in r])
            if v.size:
                print(f"{out}: {key} min {v.min():.4f} median {np.median(v):.4f} max {v.max():.4f}")
        print(f"{out}: {sum(r['within'] for r in rows)} of {len(rows)} scenes within clipped < {CLIPPED_MAX:.0%}, "
              f"median in {list(MEDIAN_RANGE)}")


if __name__ == "__main__":
    main(sys.argv[1:])
