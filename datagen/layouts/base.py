"""The layout registry: each domain module (tote.py, shelf.py, tabletop.py) registers its sampler under the
recipe's `layout` name, with what its scenes render besides the plain image; sample_scene (scene.py) looks the
sampler up by name. A new domain is its config model in recipe/models.py plus one module here."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from datagen.assets import Catalog
from datagen.recipe.models import Recipe
from datagen.spec.models import BarrierSpec, CameraSpec, ContainerSpec, CropSpec, ObjectSpec


@dataclass(frozen=True)
class Layout:
    """What a domain's sampler places before physics: objects (items and scenery), cameras, and for some domains
    containers, barriers and container crops."""

    objects: tuple[ObjectSpec, ...]
    cameras: tuple[CameraSpec, ...]
    containers: tuple[ContainerSpec, ...] = ()
    barriers: tuple[BarrierSpec, ...] = ()
    crops: tuple[CropSpec, ...] = ()


# sampler(recipe, catalog, layout rng, materials rng, cameras rng) -> Layout
Sampler = Callable[[Recipe, Catalog, np.random.Generator, np.random.Generator, np.random.Generator], Layout]


@dataclass(frozen=True)
class Domain:
    name: str
    sample: Sampler
    paired: bool = False            # also renders rgb_nobarrier (same camera and seed, ignored barriers removed)
    packaging_mask: bool = False    # also renders rgb_nopackaging and packaging.png
    check: Callable[[Recipe, str], None] | None = None   # reads the recipe's files before any work (RecipeError)


DOMAINS: dict[str, Domain] = {}


def register(name: str, *, paired: bool = False, packaging_mask: bool = False,
             check: Callable[[Recipe, str], None] | None = None):
    """Decorator: the sampler of the recipes whose `layout` is `name`."""
    def wrap(sample: Sampler) -> Sampler:
        DOMAINS[name] = Domain(name, sample, paired, packaging_mask, check)
        return sample
    return wrap


def domain(name: str) -> Domain:
    try:
        return DOMAINS[name]
    except KeyError:
        raise ValueError(f"no layout named {name!r}; known: {', '.join(sorted(DOMAINS))}") from None
