"""Run many scenes: skip complete ones (resume), retry inside each scene, log every outcome, show progress."""
from __future__ import annotations

import json
import logging
import time
from pathlib import Path

from tqdm import tqdm

from .assets import Catalog
from .pipeline import Outcome, generate_scene
from .recipe import Recipe
from .runlog import RunLog
from .sampling import dataset_classes
from .writers.scene_dir import is_complete, remove_stale_temps, write_classes

log = logging.getLogger("datagen.executors")


class DatasetMismatch(ValueError):
    """OUT already holds scenes of another recipe or seed: resuming into it would mix two datasets."""


def check_same_dataset(out: Path, recipe_hash: str, seed: int) -> None:
    """Resume only into a directory made by the same recipe (after overrides) and seed."""
    for path in sorted((Path(out) / "scenes").glob("[0-9]" * 6 + "/scene.json"))[:1]:
        spec = json.loads(path.read_text())
        if spec.get("recipe_hash") != recipe_hash or spec.get("dataset_seed") != seed:
            raise DatasetMismatch(
                f"{out} holds scenes of another recipe or seed ({path}: recipe_hash {spec.get('recipe_hash', '?')[:12]}, "
                f"seed {spec.get('dataset_seed')}; this run: {recipe_hash[:12]}, seed {seed}); use another --out")


def run_local(recipe: Recipe, catalog: Catalog, seed: int, indices: list[int], out: Path, header: dict,
              progress: bool = True) -> list[Outcome]:
    """Generate `indices` into `out` in this process, in order. Complete scenes are skipped, so a killed run
    started again continues where it stopped; partial temp dirs from the killed run are removed first."""
    out = Path(out)
    recipe_hash = recipe.digest()
    check_same_dataset(out, recipe_hash, seed)
    try:
        write_classes(out, dataset_classes(catalog))
    except ValueError as e:
        raise DatasetMismatch(str(e)) from None
    removed = remove_stale_temps(out)
    if removed:
        log.info("removed %d incomplete scene dir(s) left by an earlier run", removed)
    todo = [i for i in indices if not is_complete(out, i)]
    if len(todo) < len(indices):
        log.info("%d of %d scenes already complete in %s: skipping them", len(indices) - len(todo), len(indices), out)
    runlog = RunLog(out, {**header, "scenes": len(indices), "todo": len(todo)})
    outcomes = []
    started = time.perf_counter()
    bar = tqdm(total=len(todo), unit="scene", disable=not progress or not todo, dynamic_ncols=True,
               bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} scenes [{elapsed}<{remaining}{postfix}]")
    try:
        for index in todo:
            outcome = generate_scene(recipe, catalog, seed, index, out, recipe_hash)
            outcomes.append(outcome)
            runlog.scene(outcome)
            if not outcome.ok:
                log.warning("scene %d failed after %d attempts: %s", index, outcome.attempts, outcome.error)
            bar.update(1)
            bar.set_postfix_str(f"{60 * len(outcomes) / (time.perf_counter() - started):.2f} scenes/min", refresh=True)
    finally:
        bar.close()
        failed = [o.index for o in outcomes if not o.ok]
        runlog.close({"done": sum(o.ok for o in outcomes), "failed": failed,
                      "seconds": time.perf_counter() - started})
    return outcomes
