"""Procedural warehouse items (cartons, cans, bottles, pouches, blister cards, tubes) as textured Parts; more
kinds in goods.py, the registry of kinds and parameters in registry.py.

Every generator is a pure function of its parameters and seed: geometry comes from the parameters, the printed
label texture from `numpy.random.default_rng(seed)`; nothing touches global random state. Meshes are metres, z up,
centred on their bounding box, closed and wound outward; vertices are split where the UVs or a sharp edge need it,
so merging them by position gives a watertight surface. UVs follow the OBJ convention (origin bottom-left, v up).
"""
from __future__ import annotations

import numpy as np

from datagen.assets.generators.base import GeneratedItem, GeneratorParams
from datagen.assets.generators.labels import _GROUNDS, _palette, _Panel, _split_wrap, _srgb, _texture
from datagen.assets.generators.meshes import (
    _angles,
    _arc,
    _centre,
    _chain,
    _lathe_layout,
    _lathe_part_pieces,
    _part,
    _Piece,
    _ring_piece,
)

VERSION = "2"          # bump when any generator's output changes, so cached imports are rebuilt
BLISTER_BUBBLE_CLASS = 5   # material class "hard plastic" (datagen.materials)


# ----------------------------------------------------------------------------------------------------------------
# Mesh pieces: one UV chart each; pieces sharing a smoothing group get shared (averaged) normals where they touch.

# ----------------------------------------------------------------------------------------------------------------
# Surfaces of revolution (a lathe with UVs; trimesh.creation.revolve has none).

# ----------------------------------------------------------------------------------------------------------------
# Printed-label textures (numpy only).

# ----------------------------------------------------------------------------------------------------------------
# carton

# face: outward normal, then its 'right' and 'up' directions as seen from outside, so print reads correctly
# (right x up = outward, which also makes the grid's quads wind outward)
_BOX_FACES = (
    ("front", (0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ("right", (1, 0, 0), (0, 1, 0), (0, 0, 1)),
    ("back", (0, 1, 0), (-1, 0, 0), (0, 0, 1)),
    ("left", (-1, 0, 0), (0, -1, 0), (0, 0, 1)),
    ("top", (0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ("bottom", (0, 0, -1), (1, 0, 0), (0, -1, 0)),
)


def _box_layout(size: tuple[float, float, float]) -> tuple[dict[str, tuple[float, float]], float, np.ndarray]:
    """Unfolded carton die-line (left|front|right|back in a row, top above and bottom below the front).

    Returns each face's lower-left corner in metres, the uv-per-metre scale and the uv offset, so every face has
    its own region at one print density, and neighbouring regions meet where the faces meet on the box.
    """
    x, y, z = size
    corners = {"left": (0.0, y), "front": (y, y), "right": (y + x, y), "back": (2 * y + x, y),
               "top": (y, y + z), "bottom": (y, 0.0)}
    width, height = 2 * (x + y), z + 2 * y
    scale = 0.98 / max(width, height)
    offset = (1.0 - scale * np.array([width, height])) / 2
    return corners, scale, offset


def _axis_nodes(half: float, bevel: float, steps: int) -> np.ndarray:
    """Sample positions along one box axis: two nodes across the flat part, `steps` per bevel band.

    Band nodes sit at equal angles on the rounded edge (tan spacing), since each face covers 45 degrees of it.
    """
    inner = half - bevel
    band = inner + bevel * np.tan(np.linspace(0.0, np.pi / 4, steps + 1))
    band[-1] = half
    return np.concatenate([-band[::-1], band])


def _rounded_box(size: tuple[float, float, float], bevel: float, steps: int) -> tuple[list[_Piece], dict]:
    """A box with edges rounded to `bevel`: each face a grid on the outer box pushed onto the rounded surface.

    A point q of the outer box maps to c + bevel * normalize(q - c), c being q clamped to the inner box; points on
    shared face borders are the same q, so faces meet exactly, and the normal is exact.
    """
    half = np.asarray(size, float) / 2
    inner = half - bevel
    nodes = [_axis_nodes(h, bevel, steps) for h in half]
    corners, scale, offset = _box_layout(size)
    pieces, rects = [], {}
    for name, normal, right, up in _BOX_FACES:
        normal, right, up = (np.asarray(a, float) for a in (normal, right, up))
        ir, iu = int(np.argmax(np.abs(right))), int(np.argmax(np.abs(up)))
        a, b = np.meshgrid(nodes[ir], nodes[iu], indexing="ij")
        q = normal * half + a[..., None] * right + b[..., None] * up
        c = np.clip(q, -inner, inner)
        n = (q - c) / np.linalg.norm(q - c, axis=-1, keepdims=True)
        p = c + bevel * n
        corner = np.asarray(corners[name])
        extent = np.array([2 * half[ir], 2 * half[iu]])
        uv = offset + scale * (corner + np.stack([a + half[ir], b + half[iu]], axis=-1))
        na, nb = a.shape
        idx = np.arange(na * nb).reshape(na, nb)
        q00, q10, q11, q01 = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
        faces = np.concatenate([np.stack([q00, q10, q11], -1).reshape(-1, 3),
                                np.stack([q00, q11, q01], -1).reshape(-1, 3)])
        pieces.append(_Piece(p.reshape(-1, 3), faces, uv.reshape(-1, 2), normals=n.reshape(-1, 3)))
        lo = offset + scale * corner
        rects[name] = (_panel_rect(lo, lo + scale * extent), tuple(extent))
    return pieces, rects


def _panel_rect(lo, hi) -> tuple[float, float, float, float]:
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


_CARTON_ROLES = {"front": "front", "back": "back", "left": "glued_side", "right": "side", "top": "flap_end",
                 "bottom": "barcode_end"}


def carton(p: GeneratorParams) -> GeneratedItem:
    size, bevel = p["size"], p["bevel"]
    if bevel >= min(size) / 2:
        raise p.error("bevel", f"must be below half the smallest side ({min(size) / 2:g} m), got {bevel:g}")
    rng = p.rng()
    pal = _palette(rng)
    pieces, rects = _rounded_box(size, bevel, steps=4)
    panels = [_Panel(rect, extent, _CARTON_ROLES[name]) for name, (rect, extent) in rects.items()]
    part = _part("carton", pieces, _texture(rng, (pal, panels)), _srgb(pal.ground))
    x, y, z = size
    return GeneratedItem(_centre([part]), convex=True,
                         description=f"carton {x * 1e3:.0f} x {y * 1e3:.0f} x {z * 1e3:.0f} mm, "
                                     f"edges rounded {bevel * 1e3:.1f} mm")


# ----------------------------------------------------------------------------------------------------------------
# can

def can(p: GeneratorParams) -> GeneratedItem:
    radius, height, rim = p["radius"], p["height"], p["rim_radius"]
    if rim >= min(radius, height / 2):
        raise p.error("rim_radius", f"must be below the radius and half the height, got {rim:g}")
    segments, z0, z1 = 64, -height / 2, height / 2
    profile, starts = _chain([(0.0, z0), (radius - rim, z0)],
                             _arc((radius - rim, z0 + rim), rim, -90, 0, 6),
                             [(radius, z0 + rim), (radius, z1 - rim)],
                             _arc((radius - rim, z1 - rim), rim, 0, 90, 6),
                             [(radius - rim, z1), (0.0, z1)])
    bottom_end, top_start = starts[1], starts[4]
    side_len = float(np.linalg.norm(np.diff(profile[bottom_end:top_start + 1], axis=0), axis=1).sum())
    layout = _lathe_layout(radius, side_len, radius - rim)
    pieces = _lathe_part_pieces(profile, bottom_end, top_start, layout, segments)
    rng = p.rng()
    pal = _palette(rng)
    rim_share = rim * np.pi / 2 / side_len        # the rolled rims stay bare metal
    u0, v0, u1, v1 = layout.side
    rim_v = rim_share * (v1 - v0)
    rim_size = (layout.side_size[0], rim * np.pi / 2)
    panels = [_Panel((u0, v0, u1, v0 + rim_v), rim_size, "metal"), _Panel((u0, v1 - rim_v, u1, v1), rim_size, "metal"),
              *_split_wrap(layout.side, layout.side_size, (rim_share, 1 - rim_share)),
              _Panel(layout.bottom, layout.lid_size, "lid"), _Panel(layout.top, layout.lid_size, "lid")]
    part = _part("can", pieces, _texture(rng, (pal, panels)), _srgb(pal.ground))
    return GeneratedItem(_centre([part]), convex=True,
                         description=f"can d {2 * radius * 1e3:.0f} x {height * 1e3:.0f} mm")


# ----------------------------------------------------------------------------------------------------------------
# bottle

_BOTTLE_COLOURS = np.array([(205, 228, 240), (245, 245, 242), (40, 120, 60), (236, 110, 24), (30, 80, 170),
                            (200, 30, 40)], np.uint8)
_CAP_COLOURS = np.array([(30, 90, 200), (250, 250, 250), (220, 40, 40), (30, 30, 30), (40, 160, 70)], np.uint8)


def _bottle_profile(radius: float, height: float, neck_r: float, neck_h: float, cap_h: float):
    """Body profile: base, heel, straight wall, S-shaped shoulder, neck with a support ring, neck top (under the
    cap). Returns it with the bottom lid's end, the top lid's start, the creases and the wall's index range."""
    z0, top = -height / 2, height / 2
    neck_top = top - 0.3 * cap_h                      # hidden under the cap
    neck_base = neck_top - neck_h
    shoulder_h = min(1.6 * (radius - neck_r), 0.45 * (neck_base - z0))
    shoulder_z = neck_base - shoulder_h
    heel = 0.12 * radius
    t = np.linspace(0.0, 1.0, 13)                     # cosine S-curve: vertical tangents at both ends, so smooth
    shoulder = np.stack([neck_r + (radius - neck_r) * (1 + np.cos(np.pi * t)) / 2, shoulder_z + shoulder_h * t], 1)
    visible = (top - cap_h) - neck_base               # neck between shoulder and cap (> 0, checked by bottle())
    zr, ring_w, ring_r = neck_base + 0.45 * visible, 0.12 * visible, 1.14 * neck_r   # the PET support ring
    profile, starts = _chain([(0.0, z0), (radius - heel, z0)],
                             _arc((radius - heel, z0 + heel), heel, -90, 0, 5),
                             [(radius, z0 + heel), (radius, shoulder_z)],
                             shoulder,
                             [(neck_r, neck_base), (neck_r, zr)],
                             [(neck_r, zr), (ring_r, zr)],
                             [(ring_r, zr), (ring_r, zr + ring_w)],
                             [(ring_r, zr + ring_w), (neck_r, zr + ring_w)],
                             [(neck_r, zr + ring_w), (neck_r, neck_top)],
                             [(neck_r, neck_top), (0.0, neck_top)])
    creases = tuple(starts[5:10])                     # the ring's four corners and the neck's top edge
    return profile, starts[1], starts[9], creases, (starts[2], starts[3])


def _cap_profile(cap_r: float, z_bottom: float, z_top: float):
    round_r = min(0.15 * cap_r, 0.3 * (z_top - z_bottom))
    profile, starts = _chain([(0.0, z_bottom), (cap_r, z_bottom)], [(cap_r, z_bottom), (cap_r, z_top - round_r)],
                             _arc((cap_r - round_r, z_top - round_r), round_r, 0, 90, 4),
                             [(cap_r - round_r, z_top), (0.0, z_top)])
    return profile, starts[1], starts[3]


def bottle(p: GeneratorParams) -> GeneratedItem:
    radius, height = p["radius"], p["height"]
    neck_r, neck_h, cap_h = p["neck_radius"], p["neck_height"], p["cap_height"]
    if neck_r > 0.8 * radius:
        raise p.error("neck_radius", f"must be at most 0.8 * radius ({0.8 * radius:g} m), got {neck_r:g}")
    if neck_h <= 0.7 * cap_h:
        raise p.error("neck_height", f"must exceed 0.7 * cap_height ({0.7 * cap_h:g} m) so the neck shows, "
                                     f"got {neck_h:g}")
    if neck_h + cap_h > 0.6 * height:
        raise p.error("height", f"leaves no body under a {neck_h + cap_h:g} m neck and cap, got {height:g}")
    cap_r = min(neck_r * 1.1 + 0.0015, radius)
    segments = 48
    rng = p.rng()

    profile, bottom_end, top_start, sharp, wall = _bottle_profile(radius, height, neck_r, neck_h, cap_h)
    side_len = float(np.linalg.norm(np.diff(profile[bottom_end:top_start + 1], axis=0), axis=1).sum())
    layout = _lathe_layout(radius, side_len, radius)
    pieces = _lathe_part_pieces(profile, bottom_end, top_start, layout, segments, sharp=sharp)
    pal = _palette(rng, _BOTTLE_COLOURS)
    # label band over the straight wall, as fractions of the side's arc length (the side's v)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(profile[bottom_end:], axis=0), axis=1))])
    lo, hi = arc[wall[0] - bottom_end] / side_len, arc[wall[1] - bottom_end] / side_len
    band = (lo + 0.12 * (hi - lo), hi - 0.1 * (hi - lo))
    label_pal = _palette(rng)
    plastic = [_Panel(layout.side, layout.side_size, "plain"), _Panel(layout.bottom, layout.lid_size, "plain"),
               _Panel(layout.top, layout.lid_size, "plain")]
    body_tex = _texture(rng, (pal, plastic), (label_pal, _split_wrap(layout.side, layout.side_size, band)))
    body = _part("bottle_body", pieces, body_tex, _srgb(pal.ground))

    cap_prof, cap_bottom_end, cap_top_start = _cap_profile(cap_r, height / 2 - cap_h, height / 2)
    cap = _ribbed_cap("bottle_cap", cap_prof, cap_bottom_end, cap_top_start, cap_r, segments,
                      sharp=(cap_bottom_end,), rng=rng)
    return GeneratedItem(_centre([body, cap]), convex=False,
                         description=f"bottle d {2 * radius * 1e3:.0f} x {height * 1e3:.0f} mm with cap")


# ----------------------------------------------------------------------------------------------------------------
# pouch and tube: stacks of lens-shaped cross-sections along z, flattening into a crimped seal

def _lens_rings(a: np.ndarray, b: np.ndarray, pinch: np.ndarray, z: np.ndarray, segments: int) -> np.ndarray:
    """Cross-sections x = a cos t, y = b sin t |sin t|^pinch at heights z: pinch 0 is an ellipse, larger values
    pinch the sides into the fold where front and back film meet."""
    c, s = _angles(segments)
    x = a[:, None] * c
    y = b[:, None] * s * np.abs(s) ** pinch[:, None]
    return np.stack([x, y, np.broadcast_to(z[:, None], x.shape)], axis=-1)


def _perimeter(rings: np.ndarray) -> np.ndarray:
    return np.linalg.norm(np.diff(rings[..., :2], axis=1), axis=2).sum(axis=1)


def _conserve_film(b: np.ndarray, pinch: np.ndarray, target: float, segments: int) -> np.ndarray:
    """Half-widths a that keep each cross-section's perimeter at `target`: film does not stretch, so a puffed-up
    section is narrower than a flat one."""
    a = np.full_like(b, target / 4)
    zeros = np.zeros_like(b)
    for _ in range(60):
        a = a * target / _perimeter(_lens_rings(a, b, pinch, zeros, segments))
    return a


def _crimp(n_rows: int, amplitude: float) -> np.ndarray:
    """Extra half-thickness of a crimped seal's rows: alternating ribs, starting flush with the body. (Ribs rather
    than a sideways zigzag, which would shear the thin fold edge into inside-out slivers.)"""
    return amplitude * (np.arange(n_rows) % 2)


def _pole(ring: np.ndarray) -> np.ndarray:
    """A ring collapsed onto its centre: closes a stack with a flat fan."""
    return np.broadcast_to(ring.mean(axis=0), ring.shape)


def _stack_uv(z: np.ndarray, segments: int) -> np.ndarray:
    v = (z - z[0]) / (z[-1] - z[0])
    u = np.linspace(0.0, 1.0, segments + 1)
    return np.stack(np.broadcast_arrays(u[None, :], v[:, None]), axis=-1)


def _close_stack(rings: np.ndarray, uv: np.ndarray, breaks: list[int], folded: list[bool]) -> list[_Piece]:
    """Pieces of a stack closed by flat caps at both ends.

    `breaks` are ring indices where a crease splits the normals; `folded[i]` says whether the i-th band between
    breaks is flat film whose sides are a fold, shaded as a crease (front and back halves get their own normals;
    averaged across a knife edge they would point anywhere).
    """
    stack = np.concatenate([_pole(rings[0])[None], rings, _pole(rings[-1])[None]])
    uv = np.concatenate([uv[:1], uv, uv[-1:]])
    cuts = [1] + [k + 1 for k in breaks] + [len(stack) - 2]
    half = (rings.shape[1] - 1) // 2
    pieces = [_ring_piece(stack[:2], uv[:2], group=100), _ring_piece(stack[-2:], uv[-2:], group=101)]
    for i, (k0, k1) in enumerate(zip(cuts[:-1], cuts[1:])):
        rows = slice(k0, k1 + 1)
        if folded[i]:
            pieces.append(_ring_piece(stack[rows, :half + 1], uv[rows, :half + 1], group=2 * i))
            pieces.append(_ring_piece(stack[rows, half:], uv[rows, half:], group=2 * i + 1))
        else:
            pieces.append(_ring_piece(stack[rows], uv[rows], group=2 * i))
    return pieces


_FILM_SEAL = 0.0006            # two layers of film welded together (m)


def _wrinkle(rings: np.ndarray, envelope: np.ndarray, amplitude: float, phase: float) -> np.ndarray:
    """Film creases: the thickness (y) of each ring scaled by 1 + amplitude * a sum of waves around and along the
    bag, faded out by `envelope` (0 at the seals). Waves around use whole turns, so the UV seam closes; factors stay
    positive, so each ring stays star-shaped and the surface cannot fold through itself."""
    k, m = rings.shape[:2]
    theta = np.linspace(0.0, 2 * np.pi, m)
    t = np.linspace(0.0, 1.0, k)[:, None]
    waves = (0.5 * np.sin(3 * theta + 7.0 * t * np.pi + phase) + 0.3 * np.sin(5 * theta - 11.0 * t * np.pi + 2 * phase)
             + 0.2 * np.sin(2 * theta + 17.0 * t * np.pi + 3 * phase))
    out = rings.copy()
    out[..., 1] *= 1.0 + amplitude * envelope[:, None] * waves
    return out


def _pillow(width: float, height: float, thick: float, wrinkle: float = 0.0, phase: float = 0.0):
    """A pillow bag sealed at both ends: its pieces and the seal length."""
    segments = 48
    seal = min(0.012, 0.06 * height)
    pitch = 0.0024
    n_seal = max(int(round(seal / (pitch / 2))), 2) + 1
    zb = height / 2 - seal
    # body rows denser near the seals, where the pillow pinches fastest
    zt = zb * np.sin(np.linspace(-np.pi / 2, np.pi / 2, 27))
    puff = (1.0 - (zt / zb) ** 2) ** 0.7
    b_body = _FILM_SEAL / 2 + (thick / 2 - _FILM_SEAL / 2) * puff
    pinch_body = np.full_like(zt, 0.5)
    flat = _lens_rings(np.array([width / 2]), np.array([_FILM_SEAL / 2]), np.array([0.5]), np.zeros(1), segments)
    a_body = _conserve_film(b_body, pinch_body, float(_perimeter(flat)[0]), segments)
    a_body[[0, -1]] = width / 2
    z_seal_lo = np.linspace(-height / 2, -zb, n_seal)
    z_seal_hi = np.linspace(zb, height / 2, n_seal)
    crimp = _FILM_SEAL / 2 + _crimp(n_seal, 0.0003)
    z = np.concatenate([z_seal_lo, zt[1:-1], z_seal_hi])
    a = np.concatenate([np.full(n_seal, width / 2), a_body[1:-1], np.full(n_seal, width / 2)])
    b = np.concatenate([crimp[::-1], b_body[1:-1], crimp])
    pinch = np.full_like(z, 0.5)
    rings = _lens_rings(a, b, pinch, z, segments)
    if wrinkle > 0:
        envelope = np.concatenate([np.zeros(n_seal), puff[1:-1], np.zeros(n_seal)])
        rings = _wrinkle(rings, envelope, wrinkle, phase)
    pieces = _close_stack(rings, _stack_uv(z, segments), breaks=[n_seal - 1, len(z) - n_seal],
                          folded=[True, True, True])
    return pieces, seal


def _pillow_panels(width: float, height: float, seal: float, back_role: str = "back") -> list[_Panel]:
    s = seal / height
    back, front = _split_wrap((0.0, 0.0, 1.0, 1.0), (2 * width, height), (s, 1 - s))
    return [_Panel(back.rect, back.size, back_role), front,
            _Panel((0.0, 0.0, 1.0, s), (2 * width, seal), "seal"),
            _Panel((0.0, 1 - s, 1.0, 1.0), (2 * width, seal), "seal")]


def pouch(p: GeneratorParams) -> GeneratedItem:
    width, height, thick = p["width"], p["height"], p["thickness"]
    if thick > 0.6 * width:
        raise p.error("thickness", f"must be at most 0.6 * width for a pillow pouch, got {thick:g}")
    pieces, seal = _pillow(width, height, thick)
    rng = p.rng()
    pal = _palette(rng)
    part = _part("pouch", pieces, _texture(rng, (pal, _pillow_panels(width, height, seal))), _srgb(pal.ground))
    return GeneratedItem(_centre([part]), convex=False,
                         description=f"pillow pouch {width * 1e3:.0f} x {height * 1e3:.0f} mm, "
                                     f"{thick * 1e3:.0f} mm thick")


def tube(p: GeneratorParams) -> GeneratedItem:
    """Squeeze tube standing on its cap (axis z): round shoulder, flattening into a crimped seal on top."""
    radius, length = p["radius"], p["length"]
    if length < 5 * radius:
        raise p.error("length", f"must be at least 5 * radius ({5 * radius:g} m), got {length:g}")
    segments = 48
    cap_len, cap_r = min(radius, 0.15 * length), 0.8 * radius
    z_cap0 = -length / 2
    z_cap1 = z_cap0 + cap_len
    nozzle_r = 0.4 * radius
    z_noz0, z_noz1 = z_cap1 - 0.5 * cap_len, z_cap1 + min(0.0015, 0.02 * length)
    shoulder_h = 0.45 * (radius - nozzle_r)
    seal = min(0.01, 0.06 * length)
    z_body0, z_seal0 = z_noz1 + shoulder_h, length / 2 - seal

    t = np.linspace(0.0, 1.0, 7)[1:]
    z_sh = z_noz1 + shoulder_h * (1 - np.cos(t * np.pi / 2))
    r_sh = nozzle_r + (radius - nozzle_r) * np.sin(t * np.pi / 2)
    s = np.linspace(0.0, 1.0, 25)[1:]
    flatten = 3 * s ** 2 - 2 * s ** 3                         # round near the cap, flat near the seal
    b_body = _FILM_SEAL / 2 + (radius - _FILM_SEAL / 2) * (1 - flatten)
    pinch_body = 0.6 * flatten
    circle = _lens_rings(np.array([radius]), np.array([radius]), np.zeros(1), np.zeros(1), segments)
    a_body = _conserve_film(b_body, pinch_body, float(_perimeter(circle)[0]), segments)
    z_body = z_body0 + (z_seal0 - z_body0) * s
    n_seal = int(round(seal / 0.0012)) + 1
    z_seal = np.linspace(z_seal0, length / 2, n_seal)[1:]

    z = np.concatenate([[z_noz0, z_noz1], z_sh, z_body, z_seal])
    a = np.concatenate([[nozzle_r, nozzle_r], r_sh, a_body, np.full(n_seal - 1, a_body[-1])])
    b = np.concatenate([[nozzle_r, nozzle_r], r_sh, b_body, b_body[-1] + _crimp(n_seal, 0.0003)[1:]])
    pinch = np.concatenate([np.zeros(2 + len(r_sh)), pinch_body, np.full(n_seal - 1, pinch_body[-1])])
    rings = _lens_rings(a, b, pinch, z, segments)
    seal_start = len(z) - n_seal
    # crease at the nozzle; the body is shaded round until it has flattened halfway, then as a folded film
    half_flat = 2 + len(r_sh) + int(np.argmax(flatten > 0.5))
    pieces = _close_stack(rings, _stack_uv(z, segments), breaks=[1, half_flat, seal_start],
                          folded=[False, False, True, True])

    rng = p.rng()
    pal = _palette(rng, _GROUNDS[:2])                           # tubes are mostly white
    label_v = ((z_body0 - z_noz0) / (length / 2 - z_noz0), (z_seal0 - z_noz0) / (length / 2 - z_noz0))
    seal_v = label_v[1]
    panels = [*_split_wrap((0.0, 0.0, 1.0, 1.0), (np.pi * radius * 2, length / 2 - z_noz0), label_v),
              _Panel((0.0, seal_v, 1.0, 1.0), (np.pi * radius * 2, seal), "seal")]
    body = _part("tube_body", pieces, _texture(rng, (pal, panels)), _srgb(pal.ground))

    cap_prof, cb, ct = _tube_cap_profile(cap_r, z_cap0, z_cap1)
    cap = _ribbed_cap("tube_cap", cap_prof, cb, ct, cap_r, segments, sharp=(ct,), rng=rng)
    return GeneratedItem(_centre([body, cap]), convex=False,
                         description=f"squeeze tube d {2 * radius * 1e3:.0f} x {length * 1e3:.0f} mm with cap")


def _ribbed_cap(name: str, profile, bottom_end: int, top_start: int, cap_r: float, segments: int,
                sharp: tuple[int, ...], rng, colours: np.ndarray = _CAP_COLOURS) -> Part:
    """A screw cap from its lathe profile: ribbed side, plain lids, its own cap colour."""
    side = float(np.linalg.norm(np.diff(profile[bottom_end:top_start + 1], axis=0), axis=1).sum())
    layout = _lathe_layout(cap_r, side, cap_r)
    pieces = _lathe_part_pieces(profile, bottom_end, top_start, layout, segments, sharp=sharp)
    pal = _palette(rng, colours)
    tex = _texture(rng, (pal, [_Panel(layout.side, layout.side_size, "ribs"),
                               _Panel(layout.bottom, layout.lid_size, "plain"),
                               _Panel(layout.top, layout.lid_size, "plain")]))
    return _part(name, pieces, tex, _srgb(pal.ground))


def _tube_cap_profile(cap_r: float, z_bottom: float, z_top: float):
    """A flip-top cap standing on its flat end: rounded bottom edge, sharp top edge against the shoulder."""
    round_r = min(0.2 * cap_r, 0.3 * (z_top - z_bottom))
    profile, starts = _chain([(0.0, z_bottom), (cap_r - round_r, z_bottom)],
                             _arc((cap_r - round_r, z_bottom + round_r), round_r, -90, 0, 4),
                             [(cap_r, z_bottom + round_r), (cap_r, z_top)], [(cap_r, z_top), (0.0, z_top)])
    return profile, starts[1], starts[3]


# ----------------------------------------------------------------------------------------------------------------
# blister card

def _superellipse(segments: int, exponent: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit rounded-rectangle outline (|x|^e + |y|^e = 1), counter-clockwise."""
    c, s = _angles(segments)
    k = 2.0 / exponent
    return np.sign(c) * np.abs(c) ** k, np.sign(s) * np.abs(s) ** k


def _bubble_pieces(half_w: float, half_h: float, depth: float, y_base: float, z_mid: float,
                   card_w: float, card_h: float) -> list[_Piece]:
    """A domed bubble standing out of the card towards -y, closed by a flat back sitting inside the card."""
    segments = 64
    ux, uz = _superellipse(segments, 5.0)
    t = np.linspace(0.0, np.pi / 2, 11)
    rho = np.cos(t) ** 0.5                              # |rho|^4 + |h|^4 = 1: flat top, steep walls
    h = depth * np.sin(t) ** 0.5
    rho[-1] = 0.0
    # rings run counter-clockwise seen from -y (x = cos, z = sin) and advance towards -y, so they face outward
    dome = np.stack([rho[:, None] * half_w * ux, np.broadcast_to((y_base - h)[:, None], (len(t), segments + 1)),
                     z_mid + rho[:, None] * half_h * uz], axis=-1)
    centre = np.broadcast_to(np.array([0.0, y_base, z_mid]), dome[0].shape)
    back = np.stack([centre, dome[0]])

    def uv(r, mirror):   # projected like the card's face it sits on, mirrored for the back so it reads right
        return np.stack([0.5 + mirror * r[..., 0] / card_w, 0.5 + r[..., 2] / card_h], axis=-1)

    return [_ring_piece(back, uv(back, -1.0), group=1), _ring_piece(dome, uv(dome, 1.0), group=0)]


def blister(p: GeneratorParams) -> GeneratedItem:
    cw, ch, ct = p["card_width"], p["card_height"], p["card_thickness"]
    bw, bh, bd = p["bubble_width"], p["bubble_height"], p["bubble_depth"]
    if bw > 0.94 * cw:
        raise p.error("bubble_width", f"must leave a card border (at most {0.94 * cw:g} m), got {bw:g}")
    if bh > 0.8 * ch:
        raise p.error("bubble_height", f"must leave room for the hang tab (at most {0.8 * ch:g} m), got {bh:g}")
    if ct > 0.01:
        raise p.error("card_thickness", f"must be at most 0.01 m for a card, got {ct:g}")
    # card occupies y in [front, front + ct]; the bubble stands out by bd in front (-y): centre the union
    front = (bd - ct) / 2
    card_pieces, rects = _rounded_box((cw, ct, ch), 0.4 * ct, steps=2)
    card_pieces = [_Piece(pc.vertices + [0.0, front + ct / 2, 0.0], pc.faces, pc.uv, pc.group, pc.normals)
                   for pc in card_pieces]
    z_mid = -0.09 * ch        # centred below the hang tab (the top 18 % of the card)
    rng = p.rng()
    pal = _palette(rng)
    roles = {"front": "blister_front", "back": "back"}
    panels = [_Panel(rect, extent, roles.get(name, "plain")) for name, (rect, extent) in rects.items()]
    card = _part("blister_card", card_pieces, _texture(rng, (pal, panels)), _srgb(pal.ground))
    embed = 0.3 * ct                                    # the bubble's flange is glued into the card face
    bubble_pieces = _bubble_pieces(bw / 2, bh / 2, bd + embed, front + embed, z_mid, cw, ch)
    clear = _palette(rng, np.array([(236, 240, 244)], np.uint8))
    bubble = _part("blister_bubble", bubble_pieces, _texture(rng, (clear, [])), _srgb(clear.ground),
                   opacity=0.25, material_class=BLISTER_BUBBLE_CLASS)
    return GeneratedItem(_centre([card, bubble]), convex=False,
                         description=f"blister card {cw * 1e3:.0f} x {ch * 1e3:.0f} mm, bubble "
                                     f"{bw * 1e3:.0f} x {bh * 1e3:.0f} x {bd * 1e3:.0f} mm")
