"""Procedural textures of storage pods: a bin's woven fabric (or a hard shelf's paint) with wear and stains, and
the bin label with its EAN-13 barcode. Pure functions of their recorded parameters and seed, like textures.py.

Both images are made for metric uv (geometry/objects.py: a `boxes` primitive's uv are metres / BOX_UV_METRES),
so `threads` is a thread count per BOX_UV_METRES of fabric whatever the shelf's size."""
from __future__ import annotations

import numpy as np

from datagen.materials.textures import fractal_noise, srgb_to_linear

POD_TEXTURE_KINDS = ("bin_surface", "bin_label")

# EAN-13 (GS1 General Specifications 5.2.1): the L code of each digit; R is its complement, G its R reversed
EAN_L = ("0001101", "0011001", "0010011", "0111101", "0100011", "0110001", "0101111", "0111011", "0110111", "0001011")
EAN_PARITY = ("LLLLLL", "LLGLGG", "LLGGLG", "LLGGGL", "LGLLGG", "LGGLLG", "LGGGLL", "LGLGLG", "LGLGGL", "LGGLGL")
EAN_MODULES = 95
INK = np.array([0.02, 0.02, 0.02], dtype=np.float32)      # linear black of printed bars and text


def ean13_digits(twelve: str) -> str:
    """The 13 digits of an EAN-13 code: the 12 given and their check digit."""
    if len(twelve) != 12 or not twelve.isdigit():
        raise ValueError(f"an EAN-13 code takes 12 digits before its check digit, not {twelve!r}")
    total = sum(int(d) * (3 if k % 2 else 1) for k, d in enumerate(twelve))
    return twelve + str((10 - total % 10) % 10)


def ean13_modules(digits: str) -> np.ndarray:
    """The 95 modules (1 = bar) of a 13-digit EAN-13 code."""
    def code(d: str, side: str) -> str:
        left = EAN_L[int(d)]
        right = "".join("1" if b == "0" else "0" for b in left)
        return {"L": left, "R": right, "G": right[::-1]}[side]

    parity = EAN_PARITY[int(digits[0])]
    bits = "101" + "".join(code(d, p) for d, p in zip(digits[1:7], parity)) + "01010"
    bits += "".join(code(d, "R") for d in digits[7:]) + "101"
    return np.array([b == "1" for b in bits])


def pod_texture(kind: str, params: dict, seed: int, size: int) -> np.ndarray:
    """H x W x 3 linear RGB of a pod texture (params["colours"] are sRGB)."""
    rng = np.random.default_rng(seed)
    colours = [srgb_to_linear(c) for c in params["colours"]]
    if kind == "bin_surface":
        return _bin_surface(params, rng, np.asarray(colours[0], dtype=np.float32), size)
    if kind == "bin_label":
        return _bin_label(params, rng, colours, size)
    raise ValueError(f"unknown pod texture kind {kind!r}; kinds are {POD_TEXTURE_KINDS}")


def _weave(params: dict, rng: np.random.Generator, size: int) -> np.ndarray:
    """Plain weave shading in (0, 1]: warp over weft on alternate crossings, each yarn rounded across and dipping
    where it passes under the other, each yarn a little lighter or darker than its neighbours."""
    n = int(params["threads"])
    t = (np.arange(size) + 0.5) / size * n
    index, frac = np.floor(t).astype(np.int64), t - np.floor(t)
    across = 0.55 + 0.45 * np.sin(np.pi * frac) ** 0.6        # a yarn's round section
    along = 0.8 + 0.2 * np.sin(np.pi * frac)                   # its dip at the crossings
    yarn = rng.uniform(1 - params["yarn_variation"], 1 + params["yarn_variation"], (2, n))
    warp = (across[None, :] * along[:, None]) * yarn[0][index][None, :]             # warp yarns run along v
    weft = (across[:, None] * along[None, :]) * yarn[1][index][:, None] * 0.94
    over = (index[None, :] + index[:, None]) % 2 == 0
    return np.where(over, warp, weft).astype(np.float32)


def _bin_surface(params: dict, rng: np.random.Generator, base: np.ndarray, size: int) -> np.ndarray:
    """Fabric (threads > 0) or a hard shelf's paint (threads = 0) of one colour, worn pale in patches (abrasion,
    fuzz) and stained darker in blotches."""
    shade = _weave(params, rng, size) if params["threads"] > 0 else np.ones((size, size), np.float32)
    img = base[None, None, :] * shade[..., None]
    wear = fractal_noise(rng, size, 3.0)
    worn = np.clip((wear - (1.0 - params["wear"])) / max(params["wear"], 1e-6), 0.0, 1.0) * 0.6
    pale = np.maximum(base, 0.35 * np.ones(3, np.float32)) * 1.1
    img = img * (1 - worn[..., None]) + pale[None, None, :] * shade[..., None] * worn[..., None]
    stain = fractal_noise(rng, size, 5.0)
    blot = np.clip((stain - (1.0 - params["stains"])) / 0.06, 0.0, 1.0)
    dirt = np.array(params.get("stain_tint", (0.55, 0.48, 0.38)), dtype=np.float32)
    img = img * (1 - 0.5 * blot[..., None] * (1 - dirt[None, None, :]))
    return np.clip(img, 0.0, 1.0).astype(np.float32)


def _bin_label(params: dict, rng: np.random.Generator, colours: list, size: int) -> np.ndarray:
    """A bin label: a paper sticker (colours[0]) with an EAN-13 barcode on the left and lines of bold 'text' (the
    bin's name) beside it. The label fills the image's bottom `aspect` share of rows, where the label box's front
    face reads its box-projected uv (geometry/objects.py label_size); the rows above are the paper colour."""
    paper = np.asarray(colours[0], dtype=np.float32)
    img = np.empty((size, size, 3), dtype=np.float32)
    img[:] = paper
    top = int(round((1.0 - params["aspect"]) * size))
    rows = size - top
    modules = ean13_modules(ean13_digits(params["code"]))
    quiet = 0.05
    bar_w = params["barcode_share"] * (1 - 2 * quiet)
    x = (np.arange(size) + 0.5) / size
    module = np.floor((x - quiet) / bar_w * EAN_MODULES).astype(np.int64)
    inside = (module >= 0) & (module < EAN_MODULES)
    bars = np.zeros(size, dtype=bool)
    bars[inside] = modules[module[inside]]
    y0, y1 = top + int(0.15 * rows), top + int(0.8 * rows)
    img[y0:y1, bars] = INK
    tx0 = int((quiet * 2 + bar_w) * size)
    y = top + int(0.15 * rows)
    for line in range(int(params["text_lines"])):
        height = max(1, int(rows * (0.22 if line == 0 else 0.12)))
        x = tx0
        end = size - int(quiet * size)
        while x < end:
            word = int(size * rng.uniform(0.02, 0.07))
            img[y:y + height, x:min(x + word, end)] = INK
            x += word + max(1, int(size * rng.uniform(0.01, 0.02)))
        y += int(height * 1.7)
        if y + height > size - int(0.1 * rows):
            break
    if len(colours) > 1:                                       # a coloured stripe along the top edge
        img[top:top + max(1, int(0.08 * rows)), :] = np.asarray(colours[1], dtype=np.float32)
    return img
