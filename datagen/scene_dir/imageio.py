"""File formats of the scene directory: float32 EXR (named channels), 8-bit sRGB PNG, 8/16-bit grey PNG."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenEXR
from PIL import Image

from datagen.scene_dir import schema, tone
from datagen.spec.models import ToneSpec


def write_exr(path: Path, channels: dict[str, np.ndarray]) -> None:
    """One float32 channel per name, ZIP-compressed scanlines."""
    data = {name: np.ascontiguousarray(a, dtype=np.float32) for name, a in channels.items()}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, data) as f:
        f.write(str(path))


def read_exr(path: Path) -> dict[str, np.ndarray]:
    with OpenEXR.File(str(path), separate_channels=True) as f:
        return {name: np.array(ch.pixels) for name, ch in f.channels().items()}


def write_depth(path: Path, depth: np.ndarray) -> None:
    write_exr(path, {schema.DEPTH_CHANNEL: depth})


def write_disparity(path: Path, disparity: np.ndarray) -> None:
    write_exr(path, {schema.DISPARITY_CHANNEL: disparity})


def write_rgb_exr(path: Path, rgb: np.ndarray) -> None:
    write_exr(path, {"R": rgb[..., 0], "G": rgb[..., 1], "B": rgb[..., 2]})


def write_normals(path: Path, normal: np.ndarray) -> None:
    write_exr(path, dict(zip(schema.NORMAL_CHANNELS, (normal[..., 0], normal[..., 1], normal[..., 2]))))


def write_png(path: Path, pixels: np.ndarray) -> None:
    """uint8 RGB / grey or uint16 grey; PNG has no timestamps, so equal arrays give equal bytes."""
    if pixels.dtype == np.uint16:
        if pixels.ndim != 2:
            raise ValueError("16-bit PNGs are single-channel here")
    elif pixels.dtype != np.uint8:
        raise ValueError(f"PNG pixels must be uint8 or uint16, got {pixels.dtype}")
    image = Image.fromarray(np.ascontiguousarray(pixels))   # uint16 -> mode I;16 (16-bit grey)
    image.save(path, format="PNG", optimize=False, compress_level=6)


def read_png(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        pixels = np.asarray(im)
    return pixels.astype(np.uint16) if pixels.dtype.kind in "iu" and pixels.dtype.itemsize > 1 else pixels


def to_srgb8(linear: np.ndarray, exposure: float, curve: ToneSpec = tone.CLIP) -> np.ndarray:
    """PNG pixels = sRGB(tone(exposure * linear)), 8-bit; the default tone is a clip to [0, 1]."""
    x = tone.display(linear * exposure, curve)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)


def from_srgb8(pixels: np.ndarray) -> np.ndarray:
    """Linear values in [0, 1] of 8-bit sRGB pixels (the inverse of to_srgb8, up to its rounding)."""
    v = pixels.astype(np.float32) / 255.0
    return np.where(v <= 0.04045, v / 12.92, np.power((v + 0.055) / 1.055, 2.4)).astype(np.float32)
