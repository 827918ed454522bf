"""The colours of real storage pods: fabric bins, hard shelves and the steel frames around them.

Mobile-robot pods (the Amazon/Kiva kind) hold fabric bins in a few muted colours (mostly yellow, also grey,
blue and black), one colour per pod; hard shelving is grey, blue or black laminate or painted steel; frames are
bare (galvanised) steel or powder-coated steel. Which shades: chosen by eye from published photographs of such
pods and of warehouse racking. The numbers: the sRGB renderings of the named RAL Classic cards as listed in
Wikipedia's "List of RAL colours" (the same numbers as other published RAL-to-sRGB tables, e.g. RAL 5014 #606E8C,
RAL 5010 #0E294B; approximations of physical paint cards made for screens, not measurements of any pod). Fabric fades, so bins draw their colour from the card and then a little towards grey (`FADE`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PodColour:
    name: str                   # the RAL Classic card
    srgb: tuple[int, int, int]  # its sRGB rendering, 0-255
    uses: tuple[str, ...]       # fabric (bins), hard (shelves), frame (painted steel)

    @property
    def rgb(self) -> tuple[float, float, float]:
        return tuple(c / 255.0 for c in self.srgb)


PALETTE: tuple[PodColour, ...] = (
    PodColour("RAL 1002 sand yellow", (0xC6, 0xA6, 0x64), ("fabric",)),
    PodColour("RAL 1020 olive yellow", (0x99, 0x99, 0x50), ("fabric",)),
    PodColour("RAL 1024 ochre yellow", (0xAE, 0xA0, 0x4B), ("fabric",)),
    PodColour("RAL 1034 pastel yellow", (0xEF, 0xA9, 0x4A), ("fabric",)),
    PodColour("RAL 7035 light grey", (0xCB, 0xD0, 0xCC), ("fabric", "hard")),
    PodColour("RAL 7037 dusty grey", (0x7D, 0x7F, 0x7D), ("fabric", "hard", "frame")),
    PodColour("RAL 7040 window grey", (0x9D, 0xA1, 0xAA), ("hard", "frame")),
    PodColour("RAL 7016 anthracite grey", (0x29, 0x31, 0x33), ("hard", "frame")),
    PodColour("RAL 5014 pigeon blue", (0x60, 0x6E, 0x8C), ("fabric", "hard")),
    PodColour("RAL 5023 distant blue", (0x49, 0x67, 0x8D), ("fabric", "hard")),
    PodColour("RAL 5010 gentian blue", (0x0E, 0x29, 0x4B), ("frame",)),
    PodColour("RAL 9004 signal black", (0x28, 0x28, 0x28), ("fabric", "hard", "frame")),
    PodColour("RAL 9005 jet black", (0x0A, 0x0A, 0x0A), ("hard", "frame")),
)
# how often a pod's bins take each fabric colour: yellow pods are the common sight, the others rarer
FABRIC_WEIGHTS = {"yellow": 3.0, "grey": 1.0, "blue": 1.0, "black": 1.0}
FADE = (0.0, 0.15)          # share of the way from the card's colour to its own grey a bin has faded


def colours(use: str) -> tuple[PodColour, ...]:
    found = tuple(c for c in PALETTE if use in c.uses)
    if not found:
        raise ValueError(f"no pod colour for {use!r}; uses are fabric, hard, frame")
    return found


def _group(colour: PodColour) -> str:
    return next((g for g in FABRIC_WEIGHTS if g in colour.name), "grey")


def pick_colour(use: str, rng: np.random.Generator) -> PodColour:
    """One palette colour for `use`; fabric weights its colour groups by FABRIC_WEIGHTS."""
    options = colours(use)
    weights = np.array([FABRIC_WEIGHTS[_group(c)] if use == "fabric" else 1.0 for c in options])
    return options[int(rng.choice(len(options), p=weights / weights.sum()))]


def faded(colour: PodColour, amount: float) -> tuple[float, float, float]:
    """The colour moved `amount` of the way towards its own luminance grey (sRGB, 0-1)."""
    rgb = np.asarray(colour.rgb)
    grey = float(rgb @ (0.2126, 0.7152, 0.0722))
    return tuple(float(c) for c in (1 - amount) * rgb + amount * grey)


def in_palette(srgb, use: str, tolerance: float = 1e-6) -> PodColour | None:
    """The palette colour that `srgb` (0-1) was drawn from (itself or faded by up to FADE), or None."""
    rgb = np.asarray(srgb, dtype=np.float64)
    for colour in colours(use):
        base = np.asarray(colour.rgb)
        grey = float(base @ (0.2126, 0.7152, 0.0722))
        direction = grey - base
        denom = float(direction @ direction)
        amount = 0.0 if denom == 0 else float((rgb - base) @ direction / denom)
        if FADE[0] - tolerance <= amount <= FADE[1] + tolerance and \
                np.abs(base + amount * direction - rgb).max() <= tolerance:
            return colour
    return None
