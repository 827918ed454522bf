"""The warehouse-realism figures of rendered shelf scenes, one line per criterion: item categories (none a blob),
items per non-empty compartment, every compartment's bin colour in the pod palette, exposure of the left view's
rgb.png (clipped share, median luminance of the valid pixels), and, with --gtcheck, an independent checker's
verdict on every scene.
Usage: python tools/measure_realism.py OUT [--gtcheck PATH/gtcheck.py]     (OUT: a `datagen render` folder)
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from datagen.checks.exposure import CLIPPED_MAX, MEDIAN_RANGE, view_exposed
from datagen.checks.stats import dataset_stats
from datagen.materials.pod_palette import in_palette
from datagen.scene_dir import schema
from datagen.scene_dir.reader import complete_scenes


def bin_colours(spec: dict) -> list[str | None]:
    """The palette card of each compartment's bins (None: a colour not in the palette)."""
    objects = {o["instance_id"]: o for o in spec["objects"]}
    cards = []
    for container in spec.get("containers", []):
        material = objects[container["object_id"]]["material"]
        found = in_palette(material["texture"]["params"]["colours"][0], material["variant"])
        cards.append(found.name if found else None)
    return cards


def gtcheck(checker: Path, scene: Path) -> bool:
    done = subprocess.run([sys.executable, str(checker), str(scene)], capture_output=True, text=True)
    return done.returncode == 0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--gtcheck", type=Path, help="an independent scene checker to run on every scene")
    args = parser.parse_args()
    scenes = complete_scenes(args.out)
    stats = dataset_stats(args.out)
    comp = stats["compartments"]
    blobs = {c: n for c, n in stats["items_per_category"].items() if "blob" in c}
    print(f"{len(scenes)} scenes, {comp['count']} compartments, {100 * comp['empty_share']:.1f} % empty")
    print(f"items per non-empty compartment: mean {comp['mean_items_per_nonempty']:.2f}, "
          f"histogram {comp['items_per_compartment_histogram']}")
    print(f"categories: {stats['items_per_category']}; named blob: {blobs or 'none'}")
    cards = [card for scene in scenes for card in bin_colours(json.loads((scene / schema.SCENE_JSON).read_text()))]
    print(f"compartments with a palette bin colour: {sum(c is not None for c in cards)} of {len(cards)}")
    shown = [view_exposed(scene, json.loads((scene / schema.SCENE_JSON).read_text())["views"][0])
             for scene in scenes]
    clipped, median = np.array([s.clipped for s in shown]), np.array([s.median for s in shown])
    print(f"exposure: clipped {100 * clipped.min():.2f} / {100 * np.median(clipped):.2f} / "
          f"{100 * clipped.max():.2f} % (bound < {100 * CLIPPED_MAX:.0f} %), median luminance "
          f"{median.min():.3f} / {np.median(median):.3f} / {median.max():.3f} (bound {MEDIAN_RANGE}), "
          f"within both: {sum(s.within for s in shown)} of {len(shown)}")
    if args.gtcheck:
        verdicts = {scene.name: gtcheck(args.gtcheck, scene) for scene in scenes}
        failed = [name for name, ok in verdicts.items() if not ok]
        print(f"gtcheck PASS: {len(verdicts) - len(failed)} of {len(verdicts)}" + (f"; failed {failed}" if failed else ""))


if __name__ == "__main__":
    main()
