"""Procedural textures, bump maps and environment maps: numpy arrays made from a recorded seed and parameters.

Everything here is a pure function of its arguments (no files, no global random state), so a scene.json that
records a texture's kind, parameters and seed rebuilds the same pixels anywhere. Colour images are linear
float32 RGB (Mitsuba upsamples them to spectra); height maps are float32 in [0, 1]; all tile seamlessly,
since the noise is made in the frequency domain.

`tiles` (a material's uv_scale) is drawn into the image itself, as features `tiles` times as dense, instead of
being a Mitsuba `to_uv` transform: Mitsuba compiles a `to_uv` into the render kernel as a constant, so every
scale would be a new kernel to compile (kernel_palette.py).
"""
from __future__ import annotations

import numpy as np

from datagen.recipe.families import TEXTURE_KINDS

ENVIRONMENT_KINDS = ("sky", "studio")


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def fractal_noise(rng: np.random.Generator, size: int, frequency: float, roughness: float = 1.0) -> np.ndarray:
    """Tileable 1/f^roughness noise with features about 1/frequency of the tile wide, scaled to [0, 1]."""
    f = np.fft.fftfreq(size) * size
    radius = np.hypot(f[:, None], f[None, :])
    amplitude = np.where(radius > 0, (np.maximum(radius, frequency) / frequency) ** -(1.0 + roughness), 0.0)
    amplitude *= np.exp(-(radius / (8.0 * frequency)) ** 2)     # no energy far above the feature size
    phase = rng.uniform(0.0, 2 * np.pi, (size, size))
    field = np.real(np.fft.ifft2(amplitude * np.exp(1j * phase)))
    lo, hi = field.min(), field.max()
    return ((field - lo) / (hi - lo + 1e-12)).astype(np.float32)


def _grid(size: int):
    t = (np.arange(size) + 0.5) / size
    return np.meshgrid(t, t, indexing="xy")     # u right, v down, in [0, 1)


def _mix(a, b, t):
    t = np.asarray(t, dtype=np.float32)[..., None]
    return (1.0 - t) * np.asarray(a, dtype=np.float32) + t * np.asarray(b, dtype=np.float32)


def _smoothstep(edge0, edge1, x):
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def _rect(img, x0, y0, x1, y1, colour):
    h, w, _ = img.shape
    img[int(y0 * h):max(int(y1 * h), int(y0 * h) + 1), int(x0 * w):max(int(x1 * w), int(x0 * w) + 1)] = colour


def texture_image(kind: str, params: dict, seed: int, size: int, tiles: float = 1.0) -> np.ndarray:
    """H x W x 3 linear RGB of one procedural texture, repeated `tiles` times across the image; `params` are the
    recorded sampled parameters (their frequencies are per tile)."""
    rng = np.random.default_rng(seed)
    colours = [srgb_to_linear(c) for c in params["colours"]]
    u, v = _grid(size)
    frequency = params["frequency"] * tiles
    if kind == "noise":
        n = fractal_noise(rng, size, frequency, params.get("roughness", 1.0))
        img = _mix(colours[0], colours[1], _smoothstep(0.3, 0.7, n))
        if len(colours) > 2:
            img = _mix(img.reshape(-1, 3), colours[2], (fractal_noise(rng, size, 2 * frequency) > 0.7)
                       .ravel().astype(np.float32) * 0.8).reshape(size, size, 3)
    elif kind == "stripes":
        # an integer number of stripes along a lattice direction keeps the image seamless
        k = np.array(params["direction"], dtype=np.float64)
        phase = (k[0] * u + k[1] * v) * max(1, round(frequency))
        wobble = 0.15 * (fractal_noise(rng, size, 4.0 * tiles) - 0.5)
        t = _smoothstep(params["duty"] - 0.04, params["duty"] + 0.04, np.mod(phase + wobble, 1.0))
        img = _mix(colours[0], colours[1], t)
    elif kind == "checks":
        n = max(2, 2 * round(frequency / 2))      # even: the image stays seamless
        cell = (np.floor(u * n) + np.floor(v * n)) % 2
        img = _mix(colours[0], colours[1], cell)
    elif kind == "label":
        img = _retiled(_label(rng, colours, size), tiles)
    else:
        raise ValueError(f"unknown texture kind {kind!r}; kinds are {TEXTURE_KINDS}")
    grain = 1.0 + params.get("grain", 0.0) * (fractal_noise(rng, size, size / 8.0) - 0.5)
    return np.clip(img * grain[..., None], 0.0, 1.0).astype(np.float32)


def _label(rng: np.random.Generator, colours, size: int) -> np.ndarray:
    """A printed-label look: a background, colour bands, lines of 'text', a barcode and a logo disc."""
    background, ink, accent = colours[0], colours[1], colours[2]
    img = np.empty((size, size, 3), dtype=np.float32)
    img[:] = background
    for _ in range(int(rng.integers(1, 3))):                     # header / footer bands
        y0 = rng.uniform(0.0, 0.8)
        _rect(img, 0.0, y0, 1.0, y0 + rng.uniform(0.05, 0.2), accent)
    y = rng.uniform(0.05, 0.2)
    while y < 0.9:                                                # lines of text: runs of small dark blocks
        height = rng.uniform(0.012, 0.04)
        x = rng.uniform(0.05, 0.15)
        end = rng.uniform(0.5, 0.95)
        while x < end:
            word = rng.uniform(0.02, 0.09)
            _rect(img, x, y, min(x + word, end), y + height, ink)
            x += word + rng.uniform(0.01, 0.025)
        y += height * rng.uniform(1.5, 2.6)
    bx, by = rng.uniform(0.05, 0.6), rng.uniform(0.55, 0.8)       # barcode
    x = bx
    for _ in range(int(rng.integers(20, 40))):
        w = rng.choice([0.003, 0.006, 0.009])
        _rect(img, x, by, x + w, by + 0.12, (0.02, 0.02, 0.02))
        x += w + rng.choice([0.003, 0.006])
    u, v = _grid(size)                                            # logo disc
    cx, cy, r = rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.5), rng.uniform(0.05, 0.12)
    img[np.hypot(u - cx, v - cy) < r] = accent * 0.6 + ink * 0.4
    return img


def _retiled(img: np.ndarray, tiles: float) -> np.ndarray:
    """The image repeated `tiles` times along each axis, at its own size (nearest pixel)."""
    if tiles == 1.0:
        return img
    size = img.shape[0]
    index = (np.mod((np.arange(size) + 0.5) / size * tiles, 1.0) * size).astype(np.int64)
    return img[index][:, index]


def height_map(params: dict, seed: int, size: int, tiles: float = 1.0) -> np.ndarray:
    """H x W float32 height in [0, 1]: tileable fractal noise, `params["frequency"]` features per tile."""
    rng = np.random.default_rng(seed)
    return fractal_noise(rng, size, params["frequency"] * tiles, params.get("roughness", 1.0))


def normal_map(height: np.ndarray, tilt_deg: float) -> np.ndarray:
    """Tangent-space normal map (RGB in [0, 1] encoding [-1, 1]) of a height field, with the slope scaled so the
    RMS tilt of the normals is `tilt_deg`: a bump strength that does not depend on the object's size or uv."""
    gx = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) / 2     # wraps: the tile stays seamless
    gy = (np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) / 2
    rms = float(np.sqrt(np.mean(gx ** 2 + gy ** 2))) or 1.0
    k = np.tan(np.radians(tilt_deg)) / rms
    n = np.stack([-k * gx, k * gy, np.ones_like(height)], axis=-1)          # image rows run against +v
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return (0.5 * n + 0.5).astype(np.float32)


def environment_image(kind: str, params: dict, seed: int, height: int = 128) -> np.ndarray:
    """H x 2H x 3 linear RGB equirectangular environment (row 0 = zenith), mean radiance 1 before scaling."""
    rng = np.random.default_rng(seed)
    width = 2 * height
    theta = (np.arange(height) + 0.5) / height * np.pi             # polar angle from the zenith
    phi = (np.arange(width) + 0.5) / width * 2 * np.pi
    phi, theta = np.meshgrid(phi, theta, indexing="xy")
    elevation = np.pi / 2 - theta
    if kind == "sky":
        zenith, horizon, ground = (np.asarray(params[k], dtype=np.float32) for k in ("zenith", "horizon", "ground"))
        up = np.clip(elevation / (np.pi / 2), 0, 1) ** 0.5
        img = np.where((elevation >= 0)[..., None], _mix(horizon, zenith, up), _mix(horizon, ground,
                                                                                      np.clip(-elevation * 8, 0, 1)))
        sun_el, sun_az = np.radians(params["sun_elevation_deg"]), np.radians(params["sun_azimuth_deg"])
        cos_angle = (np.sin(elevation) * np.sin(sun_el) + np.cos(elevation) * np.cos(sun_el) * np.cos(phi - sun_az))
        angle = np.arccos(np.clip(cos_angle, -1, 1))
        sun = params["sun_strength"] * np.exp(-0.5 * (angle / np.radians(params["sun_size_deg"])) ** 2)
        img = img + sun[..., None] * np.array([1.0, 0.95, 0.85], dtype=np.float32)
        # clouds: the seed's noise field, thresholded at the cover, whitens the upper hemisphere
        noise = fractal_noise(rng, width, 6.0)[:height]
        cover = float(params.get("cloud_cover", 0.0))
        cloud = _smoothstep(1.05 - cover, 1.25 - cover, noise + 0.25) * (elevation > 0)
        img = _mix(img.reshape(-1, 3), horizon * 1.1, (0.85 * cloud).ravel()).reshape(height, width, 3)
    elif kind == "studio":
        base = float(params["backdrop"])
        mottle = 0.85 + 0.3 * fractal_noise(rng, width, 4.0)[:height]       # an uneven backdrop, from the seed
        img = np.full((height, width, 3), base, dtype=np.float32) * (mottle * (0.6 + 0.4 * np.clip(elevation + 0.5, 0, 1)))[..., None]
        for box in params["softboxes"]:
            el, az = np.radians(box["elevation_deg"]), np.radians(box["azimuth_deg"])
            d_az = np.angle(np.exp(1j * (phi - az)))
            inside = (_smoothstep(np.radians(box["width_deg"]) / 2, np.radians(box["width_deg"]) / 2 * 0.8, np.abs(d_az))
                      * _smoothstep(np.radians(box["height_deg"]) / 2, np.radians(box["height_deg"]) / 2 * 0.8,
                                    np.abs(elevation - el)))
            img = img + box["strength"] * inside[..., None]
    else:
        raise ValueError(f"unknown environment kind {kind!r}; kinds are {ENVIRONMENT_KINDS}")
    weights = np.sin(theta)[..., None]                               # solid angle per pixel
    mean = float((img * weights).sum() / (3 * weights.sum()))
    return (img / mean).astype(np.float32)
