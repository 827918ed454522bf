"""The generators by kind, their parameters with defaults, a few fixed default items, and `generate`."""
from __future__ import annotations

from types import MappingProxyType
from typing import Any, Callable, Mapping

import numpy as np

from datagen.assets.generators.base import GeneratedItem, GeneratorParams, Number
from datagen.assets.generators.goods import book, folded, jar, polybag
from datagen.assets.generators.items import VERSION, blister, bottle, can, carton, pouch, tube
from datagen.assets.generators.labels import TEXTURE_SIZE

GENERATORS: dict[str, Callable[[GeneratorParams], GeneratedItem]] = {
    "carton": carton, "can": can, "bottle": bottle, "pouch": pouch, "blister": blister, "tube": tube,
    "jar": jar, "book": book, "folded": folded, "polybag": polybag,
}

# kinds whose items are (nearly) convex, so one convex hull is a faithful collider; the rest are decomposed
CONVEX_KINDS = frozenset({"carton", "can", "jar", "book", "folded"})

# every parameter of each kind with its default; a tuple default means a vector of that length
PARAMETERS: Mapping[str, Mapping[str, Number]] = MappingProxyType({
    "carton": {"size": (0.2, 0.15, 0.1), "bevel": 0.002},
    "can": {"radius": 0.033, "height": 0.122, "rim_radius": 0.004},
    "bottle": {"radius": 0.0325, "height": 0.205, "neck_radius": 0.0135, "neck_height": 0.02, "cap_height": 0.012},
    "pouch": {"width": 0.22, "height": 0.3, "thickness": 0.07},
    "blister": {"card_width": 0.12, "card_height": 0.2, "card_thickness": 0.0008, "bubble_width": 0.07,
                "bubble_height": 0.11, "bubble_depth": 0.025},
    "tube": {"radius": 0.0175, "length": 0.19},
    "jar": {"radius": 0.04, "height": 0.11, "mouth_radius": 0.032, "cap_height": 0.016},
    "book": {"width": 0.13, "thickness": 0.025, "height": 0.2},
    "folded": {"width": 0.22, "depth": 0.18, "height": 0.04, "softness": 0.3},
    "polybag": {"width": 0.18, "height": 0.25, "thickness": 0.04, "wrinkle": 0.25, "wrinkle_phase": 1.0},
})

DEFAULT_ITEMS: dict[str, tuple[str, dict[str, Number]]] = {
    "carton_small": ("carton", {"size": (0.12, 0.08, 0.05), "bevel": 0.0015}),
    "carton_cereal": ("carton", {"size": (0.19, 0.07, 0.27), "bevel": 0.002}),
    "carton_flat": ("carton", {"size": (0.2, 0.14, 0.03), "bevel": 0.0015}),
    "can_soda": ("can", {"radius": 0.033, "height": 0.122, "rim_radius": 0.004}),
    "can_food": ("can", {"radius": 0.0365, "height": 0.11, "rim_radius": 0.003}),
    "can_tall": ("can", {"radius": 0.033, "height": 0.168, "rim_radius": 0.004}),
    "bottle_water": ("bottle", {"radius": 0.0325, "height": 0.205, "neck_radius": 0.0135, "neck_height": 0.022,
                                "cap_height": 0.012}),
    "bottle_detergent": ("bottle", {"radius": 0.045, "height": 0.26, "neck_radius": 0.017, "neck_height": 0.03,
                                    "cap_height": 0.03}),
    "pouch_snack": ("pouch", {"width": 0.22, "height": 0.3, "thickness": 0.07}),
    "pouch_small": ("pouch", {"width": 0.13, "height": 0.18, "thickness": 0.035}),
    "blister_card": ("blister", {"card_width": 0.12, "card_height": 0.2, "card_thickness": 0.0008,
                                 "bubble_width": 0.07, "bubble_height": 0.11, "bubble_depth": 0.025}),
    "tube_toothpaste": ("tube", {"radius": 0.0175, "length": 0.19}),
}

DEFAULT_CATEGORIES: dict[str, str] = {item: kind for item, (kind, _) in DEFAULT_ITEMS.items()}


def _coerce(kind: str, name: str, value: Any, default: Number) -> Number:
    """One parameter as float (or tuple of floats shaped like its default), finite and positive."""
    shape = (len(default),) if isinstance(default, tuple) else ()
    bad = ValueError(f"generator {kind!r}: parameter {name!r} must be "
                     f"{f'{shape[0]} positive numbers' if shape else 'a positive number'} (metres), got {value!r}")
    if isinstance(value, (str, bytes, bool)):
        raise bad
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise bad from None
    if arr.shape != shape or not np.all(np.isfinite(arr)) or not np.all(arr > 0):
        raise bad
    return tuple(float(x) for x in arr) if shape else float(arr)


def make_params(kind: str, params: Mapping[str, Any] | None, seed: int) -> GeneratorParams:
    """Validate a kind's parameters against its defaults; ValueError names the unknown kind or parameter."""
    if kind not in GENERATORS:
        raise ValueError(f"unknown generator kind {kind!r}; known: {', '.join(sorted(GENERATORS))}")
    defaults = PARAMETERS[kind]
    params = dict(params or {})
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise ValueError(f"generator {kind!r}: unknown parameter {unknown[0]!r}; known: {', '.join(defaults)}")
    values = {name: _coerce(kind, name, params.get(name, default), default) for name, default in defaults.items()}
    return GeneratorParams(kind, MappingProxyType(values), int(seed))


def generate(kind: str, params: Mapping[str, Any] | None, seed: int) -> GeneratedItem:
    """Build one item of `kind` (see GENERATORS / PARAMETERS); the same arguments give identical arrays."""
    p = make_params(kind, params, seed)
    return GENERATORS[kind](p)


def generate_default(item_id: str, seed: int = 0) -> GeneratedItem:
    """One of DEFAULT_ITEMS by id."""
    if item_id not in DEFAULT_ITEMS:
        raise ValueError(f"unknown default item {item_id!r}; known: {', '.join(sorted(DEFAULT_ITEMS))}")
    kind, params = DEFAULT_ITEMS[item_id]
    return generate(kind, params, seed)


__all__ = ["CONVEX_KINDS", "DEFAULT_CATEGORIES", "DEFAULT_ITEMS", "GENERATORS", "PARAMETERS", "TEXTURE_SIZE", "VERSION",
           "GeneratedItem", "GeneratorParams", "generate", "generate_default", "make_params"]
