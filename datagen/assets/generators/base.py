"""What every generator takes and returns: validated parameters with the texture seed, and the Parts made."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from datagen.assets.parts import Part

Number = float | tuple[float, ...]


@dataclass(frozen=True)
class GeneratedItem:
    """What a generator makes: its Parts (one material each), centred on their joint bounding box."""

    parts: tuple[Part, ...]
    convex: bool          # the union is (nearly) convex: its convex hull is a faithful collider
    description: str

    @property
    def triangles(self) -> int:
        return sum(p.triangles for p in self.parts)

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) min / max corner of the union of the parts."""
        v = np.concatenate([p.vertices for p in self.parts])
        return np.stack([v.min(axis=0), v.max(axis=0)])


@dataclass(frozen=True)
class GeneratorParams:
    """Validated parameters of one generator call (defaults filled in) and the seed for its texture."""

    kind: str
    values: Mapping[str, Number]
    seed: int

    def __getitem__(self, name: str) -> Any:
        return self.values[name]

    def error(self, name: str, why: str) -> ValueError:
        return ValueError(f"generator {self.kind!r}: parameter {name!r} {why}")

    def rng(self) -> np.random.Generator:
        return np.random.default_rng(self.seed)
