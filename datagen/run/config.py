"""RunConfig: what every scene of one run shares, handed whole to each scene task (in this process, a pool
worker or a Ray task) instead of a tuple of positional arguments."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from datagen.recipe.models import Recipe


@dataclass(frozen=True)
class RunConfig:
    recipe: Recipe                  # after command-line overrides
    seed: int                       # the dataset seed
    out: Path | str                 # a folder, or a URL fsspec opens (scene_dir/destination.py)
    recipe_hash: str                # recipe.digest(), written into every scene.json
    library: Path | None = None     # the asset library a worker process reads its catalog from (None: default)
