"""More retail goods on the pieces of items.py: jars (a wide-mouth bottle with a lug cap and a label), books
(cover, spine, page edges), folded soft goods (a stack of folded cloth, soft rounded edges) and wrinkled poly
bags (a pillow bag whose film is creased, with a fin seam down the back). Same rules as items.py: pure functions
of parameters and seed, the seed changes only the print, meshes closed and outward, centred on their box."""
from __future__ import annotations

import numpy as np

from datagen.assets.generators.base import GeneratedItem, GeneratorParams
from datagen.assets.generators.items import (
    _bottle_profile,
    _cap_profile,
    _pillow,
    _pillow_panels,
    _ribbed_cap,
    _rounded_box,
)
from datagen.assets.generators.labels import _palette, _Panel, _split_wrap, _srgb, _texture
from datagen.assets.generators.meshes import _centre, _lathe_layout, _lathe_part_pieces, _part

_JAR_GLASS = np.array([(236, 238, 232), (120, 70, 30), (230, 230, 236), (40, 40, 44), (246, 240, 220)], np.uint8)
_JAR_LIDS = np.array([(200, 170, 60), (190, 192, 198), (30, 30, 30), (245, 245, 245), (190, 30, 40),
                      (40, 110, 60)], np.uint8)
_FABRIC = np.array([(40, 52, 90), (200, 200, 196), (150, 30, 40), (236, 232, 220), (60, 60, 64), (90, 120, 150),
                    (180, 150, 110), (40, 90, 60), (220, 180, 190), (240, 200, 60)], np.uint8)


def jar(p: GeneratorParams) -> GeneratedItem:
    """A wide-mouth jar: heel, straight wall under a wrap label, a short shoulder into the threaded mouth, a lug
    cap nearly as wide as the body. Its convex hull differs from it only in the groove under the cap, so the
    hull is its collider."""
    radius, height, mouth, cap_h = p["radius"], p["height"], p["mouth_radius"], p["cap_height"]
    if not 0.6 * radius <= mouth <= 0.85 * radius:
        raise p.error("mouth_radius", f"must be 0.6-0.85 * radius ({0.6 * radius:g}-{0.85 * radius:g} m), "
                                      f"got {mouth:g}")
    if cap_h > 0.3 * height:
        raise p.error("cap_height", f"must be at most 0.3 * height ({0.3 * height:g} m), got {cap_h:g}")
    neck_h = 1.1 * cap_h                                 # the thread shows just below the cap
    segments = 48
    rng = p.rng()
    profile, bottom_end, top_start, sharp, wall = _bottle_profile(radius, height, mouth, neck_h, cap_h)
    side_len = float(np.linalg.norm(np.diff(profile[bottom_end:top_start + 1], axis=0), axis=1).sum())
    layout = _lathe_layout(radius, side_len, radius)
    pieces = _lathe_part_pieces(profile, bottom_end, top_start, layout, segments, sharp=sharp)
    glass = _palette(rng, _JAR_GLASS)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(profile[bottom_end:], axis=0), axis=1))])
    lo, hi = arc[wall[0] - bottom_end] / side_len, arc[wall[1] - bottom_end] / side_len
    band = (lo + rng.uniform(0.03, 0.15) * (hi - lo), hi - rng.uniform(0.03, 0.15) * (hi - lo))
    plain = [_Panel(layout.side, layout.side_size, "plain"), _Panel(layout.bottom, layout.lid_size, "plain"),
             _Panel(layout.top, layout.lid_size, "plain")]
    tex = _texture(rng, (glass, plain), (_palette(rng), _split_wrap(layout.side, layout.side_size, band)))
    body = _part("jar_body", pieces, tex, _srgb(glass.ground))
    cap_r = min(mouth * 1.1 + 0.0015, radius)
    cap_prof, cb, ct = _cap_profile(cap_r, height / 2 - cap_h, height / 2)
    cap = _ribbed_cap("jar_cap", cap_prof, cb, ct, cap_r, segments, sharp=(cb,), rng=rng, colours=_JAR_LIDS)
    return GeneratedItem(_centre([body, cap]), convex=True,
                         description=f"jar d {2 * radius * 1e3:.0f} x {height * 1e3:.0f} mm with a lug cap")


_BOOK_ROLES = {"front": "cover", "back": "back", "left": "spine", "right": "pages", "top": "pages",
               "bottom": "pages"}


def book(p: GeneratorParams) -> GeneratedItem:
    """A book standing upright, cover towards -y: printed cover and back, title on the spine (-x), cream page
    edges on the other three sides."""
    size = (p["width"], p["thickness"], p["height"])
    bevel = min(0.0008, 0.2 * min(size))
    rng = p.rng()
    pal = _palette(rng)
    pieces, rects = _rounded_box(size, bevel, steps=2)
    panels = [_Panel(rect, extent, _BOOK_ROLES[name]) for name, (rect, extent) in rects.items()]
    part = _part("book", pieces, _texture(rng, (pal, panels)), _srgb(pal.ground))
    w, t, h = size
    return GeneratedItem(_centre([part]), convex=True,
                         description=f"book {w * 1e3:.0f} x {h * 1e3:.0f} mm, {t * 1e3:.0f} mm thick")


def folded(p: GeneratorParams) -> GeneratedItem:
    """Folded cloth (a garment or towel): a flat block with edges rounded by a good share of its height, as
    folded layers are, woven texture with fold lines and sometimes stripes or a sewn label."""
    size = (p["width"], p["depth"], p["height"])
    softness = p["softness"]
    if softness >= 0.5:
        raise p.error("softness", f"must be below 0.5 (share of the height rounded off), got {softness:g}")
    rng = p.rng()
    cloth = _palette(rng, _FABRIC)
    pieces, rects = _rounded_box(size, softness * min(size), steps=4)
    panels = [_Panel(rect, extent, "fabric") for rect, extent in rects.values()]
    part = _part("folded", pieces, _texture(rng, (cloth, panels)), _srgb(cloth.ground))
    w, d, h = size
    return GeneratedItem(_centre([part]), convex=True,
                         description=f"folded cloth {w * 1e3:.0f} x {d * 1e3:.0f} x {h * 1e3:.0f} mm")


def polybag(p: GeneratorParams) -> GeneratedItem:
    """A poly bag: a pillow bag sealed at both ends, its film creased (wrinkle = relative thickness change,
    wrinkle_phase places the creases), printed front and a fin seam down the back. Concave: decomposed."""
    width, height, thick = p["width"], p["height"], p["thickness"]
    wrinkle, phase = p["wrinkle"], p["wrinkle_phase"]
    if thick > 0.6 * width:
        raise p.error("thickness", f"must be at most 0.6 * width, got {thick:g}")
    if wrinkle > 0.5:
        raise p.error("wrinkle", f"must be at most 0.5 (share of the thickness), got {wrinkle:g}")
    pieces, seal = _pillow(width, height, thick, wrinkle, phase)
    rng = p.rng()
    pal = _palette(rng)
    part = _part("polybag", pieces, _texture(rng, (pal, _pillow_panels(width, height, seal, "fin_seam"))),
                 _srgb(pal.ground))
    return GeneratedItem(_centre([part]), convex=False,
                         description=f"poly bag {width * 1e3:.0f} x {height * 1e3:.0f} mm, about "
                                     f"{thick * 1e3:.0f} mm thick, creased")
