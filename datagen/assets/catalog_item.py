"""One entry of the catalog (a primitive, a bundled asset built on first use, or a library asset), and the primitive
shapes."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

PRIMITIVES = ("box", "sphere", "cylinder")


@dataclass(frozen=True)
class CatalogItem:
    asset_id: str
    category: str
    tags: tuple[str, ...]
    origin: str                                  # primitive | bundled | library
    primitive: str | None = None                 # analytic shapes (box, sphere, cylinder), sized by the recipe
    folder: Path | None = None                   # entry folder (bundled: in the cache, made on first use)
    materialise: Callable[[], None] | None = None  # builds a bundled entry's folder if it is missing or stale


