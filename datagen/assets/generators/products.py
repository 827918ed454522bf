"""Product lines: generator parameters drawn from the sizes of real retail goods, one product per (kind, seed).

PRODUCT_SIZES is the table of bounding-box extents (mm, as the item stands in its own frame: x across its
front, y front to back, z up) each kind's products fall in, with where the figures come from; `product_params`
draws one product's parameters inside those ranges. Pure: the same kind and seed give the same product.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class SizeRange:
    extent_mm: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]   # x, y, z (min, max)
    source: str


PRODUCT_SIZES: dict[str, SizeRange] = {
    "carton": SizeRange(((40, 240), (20, 110), (40, 280)),
                        "folding cartons: medicine 90x25x60, tea 130x70x70, toothpaste 190x40x40, cereal "
                        "195x70x280 (ECMA tuck-end boxes as sold)"),
    "can": SizeRange(((52, 100), (52, 100), (55, 170)),
                     "beverage 330 ml 66x115, slim 250 ml 53x135, 500 ml 66x168; food 211x400 (68x102), "
                     "300x407 (76x112), 401x411 (99x119), tuna 85x40 omitted (see min height)"),
    "bottle": SizeRange(((50, 90), (50, 90), (140, 300)),
                        "PET 330 ml 58x165, 500 ml 65x205, 1 l 80x280; 28 mm PCO neck (r 13.5 mm), 38 mm for "
                        "sauces and detergent (r 19 mm)"),
    "jar": SizeRange(((50, 100), (50, 100), (60, 160)),
                     "glass jars: baby food 55x70, jam 370 ml 75x100, 580 ml 85x130, spreads 90x150; lug "
                     "closures 48-82 mm (mouth 0.6-0.85 of the body)"),
    "pouch": SizeRange(((100, 250), (15, 80), (140, 320)),
                       "pillow bags: crisps 40 g 130x200, 150 g 220x300, sweets 150x220; 20-80 mm puffed"),
    "polybag": SizeRange(((90, 250), (10, 75), (120, 300)),
                         "LDPE poly bags of small goods (screws, spares, socks): 100x150 to 230x300, "
                         "10-60 mm filled"),
    "blister": SizeRange(((70, 160), (12, 45), (110, 250)),
                         "hang-tab blister cards: batteries 90x170, toothbrush 60x230, tools 130x220; bubbles "
                         "10-40 mm deep"),
    "tube": SizeRange(((30, 70), (20, 45), (100, 220)),
                      "squeeze tubes: hand cream 30 ml d 25 x 110, toothpaste 75 ml d 35 x 185, 125 ml d 38 x 205"),
    "book": SizeRange(((100, 190), (8, 50), (165, 250)),
                      "mass-market paperback 106x175, B-format 129x198, trade 152x229, hardcover 160x240; "
                      "8-50 mm thick"),
    "folded": SizeRange(((120, 260), (100, 220), (15, 80)),
                        "folded retail garments and towels: T-shirt 200x250x25, hand towel 150x220x40, folded "
                        "bath towel 250x200x70, sock packs 120x100x30"),
}


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _mm(kind: str, axis: int) -> tuple[float, float]:
    lo, hi = PRODUCT_SIZES[kind].extent_mm[axis]
    return lo / 1e3, hi / 1e3


def _carton(rng):
    size = tuple(_u(rng, *_mm("carton", a)) for a in range(3))
    return {"size": size, "bevel": min(0.0015, 0.1 * min(size))}


def _can(rng):
    d = _u(rng, *_mm("can", 0))
    return {"radius": d / 2, "height": _u(rng, *_mm("can", 2)), "rim_radius": _u(rng, 0.0025, 0.0045)}


def _bottle(rng):
    d, h = _u(rng, *_mm("bottle", 0)), _u(rng, *_mm("bottle", 2))
    neck_r = _u(rng, 0.0125, min(0.02, 0.5 * d))
    cap_h = _u(rng, 0.01, 0.03)
    return {"radius": d / 2, "height": h, "neck_radius": neck_r, "neck_height": _u(rng, 0.8, 1.6) * cap_h + 0.004,
            "cap_height": cap_h}


def _jar(rng):
    d, h = _u(rng, *_mm("jar", 0)), _u(rng, *_mm("jar", 2))
    return {"radius": d / 2, "height": h, "mouth_radius": _u(rng, 0.62, 0.84) * d / 2,
            "cap_height": min(_u(rng, 0.01, 0.02), 0.28 * h)}


def _pillow_size(kind, rng):
    w, h = _u(rng, *_mm(kind, 0)), _u(rng, *_mm(kind, 2))
    lo, hi = _mm(kind, 1)
    return w, h, _u(rng, lo, min(hi, 0.5 * w) / (1.3 if kind == "polybag" else 1.0))


def _pouch(rng):
    w, h, t = _pillow_size("pouch", rng)
    return {"width": w, "height": h, "thickness": t}


def _polybag(rng):
    w, h, t = _pillow_size("polybag", rng)
    return {"width": w, "height": h, "thickness": t, "wrinkle": _u(rng, 0.1, 0.3),
            "wrinkle_phase": _u(rng, 0.01, 2 * math.pi)}


def _blister(rng):
    cw, ch = _u(rng, *_mm("blister", 0)), _u(rng, *_mm("blister", 2))
    depth = _u(rng, 0.011, 0.044)
    return {"card_width": cw, "card_height": ch, "card_thickness": 0.0008, "bubble_width": _u(rng, 0.4, 0.85) * cw,
            "bubble_height": _u(rng, 0.35, 0.75) * ch, "bubble_depth": depth}


def _tube(rng):
    d = _u(rng, 0.024, 0.04)
    return {"radius": d / 2, "length": max(_u(rng, *_mm("tube", 2)), 2.6 * d)}


def _book(rng):
    return {"width": _u(rng, *_mm("book", 0)), "thickness": _u(rng, *_mm("book", 1)),
            "height": _u(rng, *_mm("book", 2))}


def _folded(rng):
    return {"width": _u(rng, *_mm("folded", 0)), "depth": _u(rng, *_mm("folded", 1)),
            "height": _u(rng, *_mm("folded", 2)), "softness": _u(rng, 0.2, 0.4)}


_SAMPLERS: dict[str, Callable[[np.random.Generator], dict]] = {
    "carton": _carton, "can": _can, "bottle": _bottle, "jar": _jar, "pouch": _pouch, "polybag": _polybag,
    "blister": _blister, "tube": _tube, "book": _book, "folded": _folded,
}


def product_params(kind: str, seed: int) -> dict:
    """One product's generator parameters (metres), drawn inside PRODUCT_SIZES[kind] from `seed`."""
    if kind not in _SAMPLERS:
        raise ValueError(f"no product sizes for kind {kind!r}; known: {', '.join(sorted(_SAMPLERS))}")
    return _SAMPLERS[kind](np.random.default_rng([seed, 0x9D0C]))
