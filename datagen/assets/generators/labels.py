"""Printed-label textures of the procedural items (numpy only): panels, palettes, text, barcodes, wordmarks, and one
painter per panel role."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

TEXTURE_SIZE = 512
@dataclass(frozen=True)
class _Panel:
    rect: tuple[float, float, float, float]   # u0, v0, u1, v1 in the texture (OBJ convention, v up)
    size: tuple[float, float]                 # metres of the item's surface that rect covers (width, height)
    role: str                                 # what is printed there (see _ROLES)


class _Canvas:
    """Draws into one panel of the image in the panel's physical coordinates (metres, origin bottom-left)."""

    def __init__(self, image: np.ndarray, panel: _Panel):
        n = image.shape[0]
        u0, v0, u1, v1 = panel.rect
        self.image, (self.w, self.h) = image, panel.size
        self.cols = (u0 * n, u1 * n)
        self.rows = ((1.0 - v1) * n, (1.0 - v0) * n)        # image row 0 is v = 1
        self.clip = (int(round(self.rows[0])), int(round(self.rows[1])),
                     int(round(self.cols[0])), int(round(self.cols[1])))

    def _px(self, x: float, y: float) -> tuple[float, float]:
        col = self.cols[0] + (self.cols[1] - self.cols[0]) * x / self.w
        row = self.rows[1] - (self.rows[1] - self.rows[0]) * y / self.h
        return row, col

    def rect(self, x0: float, y0: float, x1: float, y1: float, color) -> None:
        r0, c0 = self._px(x0, y1)
        r1, c1 = self._px(x1, y0)
        r0, r1, c0, c1 = int(round(r0)), int(round(r1)), int(round(c0)), int(round(c1))
        r1, c1 = max(r1, r0 + 1), max(c1, c0 + 1)         # keep hairlines visible
        rt, rb, cl, cr = self.clip
        r0, r1, c0, c1 = max(r0, rt), min(r1, rb), max(c0, cl), min(c1, cr)
        if r1 > r0 and c1 > c0:
            self.image[r0:r1, c0:c1] = color

    def fill(self, color) -> None:
        self.rect(0.0, 0.0, self.w, self.h, color)

    def ellipse(self, cx: float, cy: float, rx: float, ry: float, color) -> None:
        rt, rb, cl, cr = self.clip
        r_a, c_a = self._px(cx - rx, cy + ry)
        r_b, c_b = self._px(cx + rx, cy - ry)
        r0, r1 = max(int(np.floor(r_a)), rt), min(int(np.ceil(r_b)) + 1, rb)
        c0, c1 = max(int(np.floor(c_a)), cl), min(int(np.ceil(c_b)) + 1, cr)
        if r1 <= r0 or c1 <= c0:
            return
        rc, cc = self._px(cx, cy)
        hr, hc = max((r_b - r_a) / 2, 0.5), max((c_b - c_a) / 2, 0.5)
        rr, cc_ = np.mgrid[r0:r1, c0:c1]
        inside = ((rr + 0.5 - rc) / hr) ** 2 + ((cc_ + 0.5 - cc) / hc) ** 2 <= 1.0
        self.image[r0:r1, c0:c1][inside] = color


_GROUNDS = np.array([(246, 244, 238), (250, 250, 250), (196, 158, 112), (200, 32, 44), (28, 68, 156),
                     (248, 196, 36), (36, 128, 72), (236, 116, 28), (112, 40, 120), (24, 24, 30)], np.uint8)
_ACCENTS = np.array([(220, 30, 40), (20, 90, 200), (250, 210, 40), (30, 150, 80), (250, 250, 250),
                     (20, 20, 20), (240, 120, 20), (0, 160, 200), (160, 20, 100)], np.uint8)


@dataclass(frozen=True)
class _Palette:
    ground: np.ndarray
    accent: np.ndarray
    accent2: np.ndarray
    ink: np.ndarray


def _luma(c: np.ndarray) -> float:
    return float(np.dot(c, (0.299, 0.587, 0.114)) / 255.0)


def _hsv(h: float, s: float, v: float) -> np.ndarray:
    i, f = int(h * 6) % 6, h * 6 - int(h * 6)
    p, q, t = v * (1 - s), v * (1 - f * s), v * (1 - (1 - f) * s)
    rgb = [(v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q)][i]
    return np.round(np.array(rgb) * 255).astype(np.uint8)


def _random_colours(rng: np.random.Generator, n: int) -> np.ndarray:
    """Brand colours off any fixed table: any hue, mostly saturated, some pastel or dark."""
    return np.stack([_hsv(rng.random(), rng.choice([rng.uniform(0.55, 1.0), rng.uniform(0.1, 0.4)]),
                          rng.choice([rng.uniform(0.6, 1.0), rng.uniform(0.15, 0.4)])) for _ in range(n)])


def _palette(rng: np.random.Generator, grounds: np.ndarray = _GROUNDS) -> _Palette:
    """A ground from `grounds`, or (for the full table, half of the time) a colour of any hue; two accents that
    stand out from it, from the accent table or drawn freely, so no two products share a palette by rule."""
    ground = grounds[rng.integers(len(grounds))]
    if grounds is _GROUNDS and rng.random() < 0.5:
        ground = _random_colours(rng, 1)[0]
    accents = np.concatenate([_ACCENTS, _random_colours(rng, 6)])
    # accents must stand out from the ground, or bands vanish
    far = [a for a in accents if np.abs(a.astype(int) - ground.astype(int)).sum() > 160]
    if len(far) < 2:
        far = [np.array((20, 20, 20), np.uint8), np.array((250, 250, 250), np.uint8)]
    a1, a2 = (far[i] for i in rng.choice(len(far), 2, replace=False))
    ink = np.array((20, 20, 24) if _luma(ground) > 0.55 else (245, 245, 245), np.uint8)
    return _Palette(ground, a1, a2, ink)


def _text(cv: _Canvas, rng: np.random.Generator, box: tuple[float, float, float, float], char_h: float,
          color, max_lines: int = 40) -> None:
    """Lines of 'words' (small blocks) filling box = (x0, y0, x1, y1), top to bottom, ragged right."""
    x0, y0, x1, y1 = box
    y = y1 - char_h
    for _ in range(max_lines):
        if y < y0:
            break
        x = x0
        while True:
            w = rng.integers(2, 10) * 0.6 * char_h
            if x + w > x1:
                break
            cv.rect(x, y, x + w, y + 0.7 * char_h, color)
            x += w + 0.5 * char_h
        y -= 1.6 * char_h


def _barcode(cv: _Canvas, rng: np.random.Generator, x: float, y: float, w: float, h: float) -> None:
    cv.rect(x - 0.08 * w, y - 0.15 * h, x + 1.08 * w, y + 1.05 * h, (252, 252, 252))
    module, pos = w / 95.0, x
    while pos < x + w:
        bar = rng.integers(1, 4) * module
        cv.rect(pos, y, min(pos + bar, x + w), y + h, (15, 15, 15))
        pos += bar + rng.integers(1, 4) * module
    _text(cv, rng, (x, y - 0.14 * h, x + w, y - 0.02 * h), 0.1 * h, (15, 15, 15), max_lines=1)


def _on(color: np.ndarray) -> tuple[int, int, int]:
    """Ink that reads on a given colour."""
    return (20, 20, 24) if _luma(color) > 0.55 else (250, 250, 250)


def _wordmark(cv: _Canvas, rng: np.random.Generator, box: tuple[float, float, float, float], color,
              hole_color) -> None:
    """A brand name: a row of letter-sized blocks, some with counters (holes) like o, a, e, centred in box."""
    x0, y0, x1, y1 = box
    h = y1 - y0
    widths = rng.uniform(0.45, 0.8, rng.integers(4, 9)) * h
    gap = 0.14 * h
    k = min(1.0, (x1 - x0) / (widths.sum() + gap * (len(widths) - 1)))     # squeeze long names into the box
    x = (x0 + x1) / 2 - k * (widths.sum() + gap * (len(widths) - 1)) / 2
    for w in widths * k:
        top = y1 if rng.random() < 0.75 else y0 + 0.72 * h                  # some lower-case letters
        cv.rect(x, y0, x + w, top, color)
        if rng.random() < 0.45:
            cv.rect(x + 0.3 * w, y0 + 0.22 * h, x + 0.7 * w, top - 0.22 * h, hole_color)
        x += w + gap * k


def _brand_block(cv: _Canvas, rng: np.random.Generator, pal: _Palette, x0: float, x1: float, y: float,
                 height: float) -> None:
    cv.rect(x0, y - 0.3 * height, x1, y + 1.3 * height, pal.accent)
    _wordmark(cv, rng, (x0 + 0.06 * (x1 - x0), y, x1 - 0.06 * (x1 - x0), y + height), _on(pal.accent), pal.accent)


def _front_classic(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Colour bands, a brand block, the 'product photo' below it, small print at the foot."""
    w, h = cv.w, cv.h
    for _ in range(rng.integers(1, 4)):                        # full-width colour bands
        y, bh = rng.uniform(0.0, 0.9) * h, rng.uniform(0.02, 0.12) * h
        cv.rect(0.0, y, w, y + bh, pal.accent2 if rng.random() < 0.5 else pal.accent)
    brand_h = min(0.1 * h, 0.16 * w)
    _brand_block(cv, rng, pal, 0.08 * w, 0.92 * w, rng.uniform(0.62, 0.78) * h, brand_h)
    cx, cy, r = rng.uniform(0.35, 0.65) * w, rng.uniform(0.3, 0.45) * h, min(0.22 * w, 0.16 * h)
    cv.ellipse(cx, cy, r, r, pal.accent2)                      # the 'product photo'
    cv.ellipse(cx + 0.3 * r, cy + 0.3 * r, 0.35 * r, 0.35 * r, (250, 250, 250))


def _front_split(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A colour block over one side, the brand across the other, a badge in a corner."""
    w, h = cv.w, cv.h
    k = rng.uniform(0.3, 0.5)
    left = rng.random() < 0.5
    cv.rect(0.0 if left else (1 - k) * w, 0.0, k * w if left else w, h, pal.accent)
    x0, x1 = (k * w, w) if left else (0.0, (1 - k) * w)
    _wordmark(cv, rng, (x0 + 0.08 * (x1 - x0), 0.55 * h, x1 - 0.08 * (x1 - x0), 0.55 * h + min(0.1 * h, 0.2 * (x1 - x0))),
              pal.ink, pal.ground)
    r = min(0.12 * w, 0.1 * h)
    bx = (k * w / 2) if left else ((1 - k / 2) * w)
    cv.ellipse(bx, 0.3 * h, r, r, pal.accent2)                  # a round badge ('new', 'x% more')
    cv.ellipse(bx, 0.3 * h, 0.6 * r, 0.6 * r, _on(pal.accent2))


def _front_window(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Full-bleed accent with a large framed panel in the middle (a 'window' on the product) and the brand above."""
    w, h = cv.w, cv.h
    cv.fill(pal.accent)
    m = rng.uniform(0.08, 0.16)
    cv.rect(m * w, 0.15 * h, (1 - m) * w, 0.65 * h, pal.ground)
    cv.rect((m + 0.05) * w, 0.2 * h, (0.95 - m) * w, 0.6 * h, pal.accent2)
    for _ in range(rng.integers(2, 6)):                        # shapes of the 'photo'
        cv.ellipse(rng.uniform(0.3, 0.7) * w, rng.uniform(0.28, 0.52) * h, rng.uniform(0.04, 0.14) * w,
                   rng.uniform(0.03, 0.1) * h, _random_colours(rng, 1)[0])
    _wordmark(cv, rng, (0.1 * w, 0.72 * h, 0.9 * w, 0.72 * h + min(0.12 * h, 0.18 * w)), _on(pal.accent), pal.accent)


def _front_stripes(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Diagonal stripes (stepped), the brand on a plain bar, a price-flash rectangle."""
    w, h = cv.w, cv.h
    pitch, steps = rng.uniform(0.08, 0.2) * max(w, h), 32
    for j in range(steps):                                     # rows of sheared stripe pieces
        y = j * h / steps
        for k in range(-int(h / pitch) - 1, int(w / pitch) + 1):
            x = k * pitch + y
            cv.rect(x, y, x + pitch / 2, y + h / steps, pal.accent)
    cv.rect(0.0, 0.58 * h, w, 0.78 * h, pal.ground)
    _wordmark(cv, rng, (0.1 * w, 0.62 * h, 0.9 * w, 0.74 * h), pal.accent2, pal.ground)
    cv.rect(0.55 * w, 0.2 * h, 0.92 * w, 0.36 * h, pal.accent2)
    _text(cv, rng, (0.58 * w, 0.23 * h, 0.9 * w, 0.33 * h), 0.035 * h, _on(pal.accent2), max_lines=2)


_FRONT_LAYOUTS = (_front_classic, _front_split, _front_window, _front_stripes)


def _paint_front(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """One of several layouts (drawn per product), with small print at the foot."""
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    _FRONT_LAYOUTS[int(rng.integers(len(_FRONT_LAYOUTS)))](cv, rng, pal)
    char = float(np.clip(0.02 * h, 0.0015, 0.004))
    _text(cv, rng, (0.08 * w, 0.04 * h, 0.7 * w, 0.12 * h), char, pal.ink, max_lines=3)


def _paint_blister_front(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Hang tab with the brand on top, the product's picture where the bubble sits, small print at the foot."""
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    cv.rect(0.0, 0.82 * h, w, h, pal.accent2)
    _wordmark(cv, rng, (0.12 * w, 0.86 * h, 0.88 * w, 0.95 * h), _on(pal.accent2), pal.accent2)
    cv.ellipse(0.5 * w, 0.975 * h, 0.07 * w, 0.012 * h, (30, 30, 34))          # printed hang-hole outline
    cv.ellipse(0.5 * w, 0.975 * h, 0.06 * w, 0.008 * h, pal.accent2)
    cv.rect(0.2 * w, 0.25 * h, 0.8 * w, 0.7 * h, pal.accent)
    cv.ellipse(0.5 * w, 0.47 * h, 0.2 * w, 0.14 * h, _on(pal.accent))
    char = float(np.clip(0.015 * h, 0.0012, 0.003))
    _text(cv, rng, (0.06 * w, 0.02 * h, 0.94 * w, 0.08 * h), char, pal.ink, max_lines=3)


def _paint_back(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    cv.rect(0.0, 0.88 * h, w, 0.96 * h, pal.accent)
    char = float(np.clip(0.018 * h, 0.0012, 0.0035))
    _text(cv, rng, (0.07 * w, 0.45 * h, 0.93 * w, 0.84 * h), char, pal.ink)
    table = (0.07 * w, 0.1 * h, 0.5 * w, 0.4 * h)               # a nutrition-table-like grid
    cv.rect(*table, (250, 250, 250))
    for i in range(8):
        y = table[1] + (i + 0.5) * (table[3] - table[1]) / 8
        cv.rect(table[0] + 0.02 * w, y, table[2] - 0.02 * w, y + 0.3 * char, (30, 30, 30))
    bw = min(0.32 * w, 0.04)
    _barcode(cv, rng, 0.6 * w, 0.12 * h, bw, min(0.6 * bw, 0.25 * h))


def _paint_side(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    cv.rect(0.0, 0.8 * h, w, 0.86 * h, pal.accent)
    cv.rect(0.0, 0.1 * h, w, 0.13 * h, pal.accent2)
    char = float(np.clip(0.03 * w, 0.0012, 0.003))
    _text(cv, rng, (0.1 * w, 0.2 * h, 0.9 * w, 0.75 * h), char, pal.ink, max_lines=12)


def _paint_end(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    cv.rect(0.0, 0.0, w, 0.2 * h, pal.accent)
    char = float(np.clip(0.06 * h, 0.0012, 0.003))
    _text(cv, rng, (0.06 * w, 0.3 * h, 0.6 * w, 0.9 * h), char, pal.ink, max_lines=4)


def _paint_barcode_end(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    _paint_end(cv, rng, pal)
    bh = 0.5 * cv.h
    _barcode(cv, rng, 0.65 * cv.w, 0.35 * cv.h, min(0.3 * cv.w, 1.6 * bh), bh)


_TIN = np.array((188, 190, 196), np.uint8)


def _paint_metal(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    cv.fill(_TIN)


def _paint_lid(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Tin-plate lid: metal with embossed rings (printed as shades)."""
    w, h = cv.w, cv.h
    cv.fill(_TIN)
    for k, shade in ((0.98, 150), (0.9, 205), (0.84, 170), (0.6, 182)):
        cv.ellipse(w / 2, h / 2, k * w / 2, k * h / 2, (shade, shade, shade + 6))
    if rng.random() < 0.5:                                     # a pull tab
        cv.rect(0.42 * w, 0.55 * h, 0.58 * w, 0.8 * h, (150, 152, 160))
        cv.ellipse(0.5 * w, 0.72 * h, 0.04 * w, 0.04 * h, (120, 120, 128))


def _paint_plain(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    cv.fill(pal.ground)


def _paint_ribs(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A cap's knurled side: fine vertical ribs in a darker shade."""
    cv.fill(pal.ground)
    dark = (pal.ground.astype(float) * 0.75).astype(np.uint8)
    pitch = 0.0012
    for i in range(int(cv.w / pitch)):
        cv.rect(i * pitch, 0.1 * cv.h, i * pitch + 0.4 * pitch, 0.9 * cv.h, dark)


def _paint_seal(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Crimped seal: the film's ground with fine crimp lines across."""
    cv.fill(pal.ground)
    dark = (pal.ground.astype(float) * 0.8).astype(np.uint8)
    pitch = 0.0012
    for i in range(int(cv.h / pitch)):
        cv.rect(0.0, i * pitch, cv.w, i * pitch + 0.35 * pitch, dark)


def _paint_flap_end(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A carton's tuck end: the end print, with the tuck flap's fold line, its side cuts and a thumb notch."""
    _paint_end(cv, rng, pal)
    w, h, crease = cv.w, cv.h, (pal.ground.astype(float) * 0.55).astype(np.uint8)
    line = max(0.004 * min(w, h), 0.0004)
    cv.rect(0.0, 0.08 * h, w, 0.08 * h + line, crease)              # fold of the dust flap under the tuck
    cv.rect(0.02 * w, 0.92 * h, 0.98 * w, 0.92 * h + line, crease)   # the tuck flap's cut along the far edge
    for x in (0.02 * w, 0.98 * w - line):
        cv.rect(x, 0.08 * h, x + line, 0.92 * h, crease)
    cv.ellipse(0.5 * w, 0.95 * h, 0.06 * w, 0.04 * h, crease)        # thumb notch


def _paint_glued_side(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A carton side with the manufacturer's glue flap: a seam line near one edge."""
    _paint_side(cv, rng, pal)
    seam = (pal.ground.astype(float) * 0.7).astype(np.uint8)
    cv.rect(0.06 * cv.w, 0.0, 0.06 * cv.w + max(0.004 * cv.w, 0.0004), cv.h, seam)


def _paint_cover(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A book's front cover: full-bleed art (blocks and discs), title and author."""
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    for _ in range(rng.integers(2, 7)):
        c = _random_colours(rng, 1)[0]
        if rng.random() < 0.5:
            cv.ellipse(rng.uniform(0, w), rng.uniform(0.2, 0.7) * h, rng.uniform(0.1, 0.4) * w,
                       rng.uniform(0.1, 0.3) * h, c)
        else:
            x, y = rng.uniform(0, w), rng.uniform(0.1, 0.6) * h
            cv.rect(x, y, x + rng.uniform(0.1, 0.6) * w, y + rng.uniform(0.05, 0.3) * h, c)
    cv.rect(0.0, 0.72 * h, w, 0.92 * h, pal.accent)
    _wordmark(cv, rng, (0.08 * w, 0.76 * h, 0.92 * w, 0.88 * h), _on(pal.accent), pal.accent)
    _wordmark(cv, rng, (0.25 * w, 0.04 * h, 0.75 * w, 0.09 * h), pal.ink, pal.ground)


def _paint_spine(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A book's spine: title running along it, publisher's mark at the foot."""
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    cv.rect(0.0, 0.86 * h, w, 0.9 * h, pal.accent)
    for _ in range(rng.integers(6, 14)):                       # title letters stacked along the spine
        y = rng.uniform(0.2, 0.82) * h
        cv.rect(0.25 * w, y, 0.75 * w, y + rng.uniform(0.01, 0.025) * h, pal.ink)
    cv.ellipse(0.5 * w, 0.08 * h, 0.25 * w, 0.25 * w, pal.accent2)


def _paint_pages(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A book's page edges: cream paper with fine lines of the leaves."""
    cream = np.array((236, 230, 212), np.uint8)
    cv.fill(cream)
    dark = (cream.astype(float) * 0.9).astype(np.uint8)
    across = cv.w < cv.h                                        # leaves run along the longer side
    n = int((cv.w if across else cv.h) / 0.0009)
    for i in range(n):
        t = (i + rng.random()) * 0.0009
        if across:
            cv.rect(t, 0.0, t + 0.0002, cv.h, dark)
        else:
            cv.rect(0.0, t, cv.w, t + 0.0002, dark)


def _paint_fabric(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """Folded cloth: the ground colour with a woven check of faint threads, sometimes stripes, shaded fold lines
    (the stacked layers of a folded garment or towel) and a small sewn-in label."""
    w, h = cv.w, cv.h
    cv.fill(pal.ground)
    thread = 0.0015
    light = np.clip(pal.ground.astype(int) + 14, 0, 255).astype(np.uint8)
    for i in range(int(w / thread)):
        cv.rect(i * thread, 0.0, i * thread + 0.4 * thread, h, light)
    if rng.random() < 0.4:                                     # stripes of a towel or shirt
        pitch = rng.uniform(0.008, 0.03)
        for i in range(int(h / pitch)):
            cv.rect(0.0, i * pitch, w, i * pitch + 0.35 * pitch, pal.accent)
    fold = (pal.ground.astype(float) * 0.6).astype(np.uint8)
    for _ in range(rng.integers(1, 4)):
        y = rng.uniform(0.15, 0.85) * h
        cv.rect(0.0, y, w, y + max(0.004 * h, 0.0006), fold)
    if rng.random() < 0.5:
        x, y = rng.uniform(0.1, 0.7) * w, rng.uniform(0.1, 0.7) * h
        cv.rect(x, y, x + 0.02, y + 0.012, (245, 245, 240))
        _text(cv, rng, (x + 0.002, y + 0.002, x + 0.018, y + 0.01), 0.002, (30, 30, 30), max_lines=2)


def _paint_fin_seam(cv: _Canvas, rng: np.random.Generator, pal: _Palette) -> None:
    """A poly bag's back: the back print with the long fin seam down the middle."""
    _paint_back(cv, rng, pal)
    seam = (pal.ground.astype(float) * 0.7).astype(np.uint8)
    cv.rect(0.48 * cv.w, 0.0, 0.52 * cv.w, cv.h, seam)


_ROLES: dict[str, Callable[[_Canvas, np.random.Generator, _Palette], None]] = {
    "front": _paint_front, "blister_front": _paint_blister_front, "back": _paint_back, "side": _paint_side,
    "end": _paint_end, "barcode_end": _paint_barcode_end, "lid": _paint_lid, "metal": _paint_metal,
    "plain": _paint_plain, "ribs": _paint_ribs, "seal": _paint_seal, "flap_end": _paint_flap_end,
    "glued_side": _paint_glued_side, "cover": _paint_cover, "spine": _paint_spine, "pages": _paint_pages,
    "fabric": _paint_fabric, "fin_seam": _paint_fin_seam,
}


def _texture(rng: np.random.Generator, *layers: tuple[_Palette, list[_Panel]]) -> np.ndarray:
    """A 512x512 print: the first palette's ground everywhere, then each layer's panels painted by role in that
    layer's palette (so a label can differ from the plastic under it), plus faint print noise."""
    image = np.empty((TEXTURE_SIZE, TEXTURE_SIZE, 3), np.uint8)
    image[:] = layers[0][0].ground
    for pal, panels in layers:
        for panel in panels:
            _ROLES[panel.role](_Canvas(image, panel), rng, pal)
    noise = rng.integers(-2, 3, size=image.shape[:2] + (1,))
    return np.clip(image.astype(np.int16) + noise, 0, 255).astype(np.uint8)


def _split_wrap(rect: tuple[float, float, float, float], size: tuple[float, float],
                v_range: tuple[float, float] = (0.0, 1.0)) -> list[_Panel]:
    """A label wrapped around a side: back on the first half of u (facing +y), front on the second (facing -y)."""
    u0, v0, u1, v1 = rect
    um = (u0 + u1) / 2
    va, vb = v0 + (v1 - v0) * v_range[0], v0 + (v1 - v0) * v_range[1]
    w, h = size[0] / 2, size[1] * (v_range[1] - v_range[0])
    return [_Panel((u0, va, um, vb), (w, h), "back"), _Panel((um, va, u1, vb), (w, h), "front")]


def _srgb(color: np.ndarray) -> tuple[float, float, float]:
    return tuple(float(c) / 255.0 for c in color)


