"""A folder of photos: which files are photos (and which pairs are stereo), their pixels as linear RGB, their
aligned depth (16-bit PNG in mm, EXR or NPY in m) and the camera's intrinsics. Every problem is a PhotoError with
one line naming the file and what is wrong, raised before any rendering."""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from datagen.geometry.cameras import intrinsics
from datagen.scene_dir.imageio import read_exr

PHOTO_SUFFIXES = (".png", ".jpg", ".jpeg")
DEPTH_SUFFIXES = (".png", ".exr", ".npy")       # png: 16-bit millimetres; exr, npy: metres
STEREO_SUFFIXES = ("_left", "_right")            # NAME_left.png + NAME_right.png: a rectified stereo pair


class PhotoError(ValueError):
    """A photo, its depth or its intrinsics cannot be used; the message is one line naming the file."""


@dataclass(frozen=True)
class Photo:
    path: Path
    srgb: np.ndarray            # H x W x 3 uint8, as in the file
    sha256: str
    depth: np.ndarray | None    # H x W float32 metres, 0 = unknown
    depth_path: Path | None

    @property
    def size(self) -> tuple[int, int]:
        return self.srgb.shape[1], self.srgb.shape[0]


@dataclass(frozen=True)
class Shot:
    """What one output scene is made from: one photo, or a rectified stereo pair (left first)."""

    name: str
    paths: tuple[Path, ...]


def find_shots(folder: Path) -> list[Shot]:
    """Photos in a folder, sorted by name; NAME_left / NAME_right with the same suffix make one stereo shot."""
    files = sorted(p for p in Path(folder).iterdir() if p.is_file() and p.suffix.lower() in PHOTO_SUFFIXES)
    by_stem = {p.stem: p for p in files}
    shots, used = [], set()
    for p in files:
        if p in used:
            continue
        if p.stem.endswith("_left") and p.stem[:-5] + "_right" in by_stem:
            right = by_stem[p.stem[:-5] + "_right"]
            shots.append(Shot(p.stem[:-5], (p, right)))
            used |= {p, right}
        elif not (p.stem.endswith("_right") and p.stem[:-6] + "_left" in by_stem):
            shots.append(Shot(p.stem, (p,)))
            used.add(p)
    return shots


def read_photo(path: Path, depth_dir: Path | None) -> Photo:
    data = _read_bytes(path)
    try:
        with Image.open(path) as im:
            im.load()
            srgb = np.asarray(im.convert("RGB"))
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as e:
        raise PhotoError(f"{path}: not a readable PNG/JPEG image ({e})") from None
    depth, depth_path = None, None
    if depth_dir is not None:
        depth_path = depth_file(Path(depth_dir), path.stem)
        if depth_path is not None:
            depth = read_depth(depth_path)
            if depth.shape != srgb.shape[:2]:
                raise PhotoError(f"{depth_path}: depth is {depth.shape[1]}x{depth.shape[0]}, its photo {path.name} is "
                                 f"{srgb.shape[1]}x{srgb.shape[0]}; expected the same size (aligned depth)")
    return Photo(path, srgb, hashlib.sha256(data).hexdigest(), depth, depth_path)


def _read_bytes(path: Path) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as e:
        raise PhotoError(f"{path}: cannot be read ({e.strerror})") from None


def depth_file(depth_dir: Path, stem: str) -> Path | None:
    """The depth of photo STEM in depth_dir: STEM.png / .exr / .npy (STEM_depth.* also), or None."""
    for name in (stem, f"{stem}_depth"):
        for suffix in DEPTH_SUFFIXES:
            if (depth_dir / f"{name}{suffix}").is_file():
                return depth_dir / f"{name}{suffix}"
    return None


def read_depth(path: Path) -> np.ndarray:
    """Metres, float32, 0 where unknown (NaN, inf and negative values count as unknown)."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            depth = np.load(path, allow_pickle=False).astype(np.float64)
        elif suffix == ".exr":
            channels = read_exr(path)
            depth = np.asarray(channels.get("Z", next(iter(channels.values()))), dtype=np.float64)
        else:
            with Image.open(path) as im:
                pixels = np.asarray(im)
            if pixels.dtype.kind not in "iu" or pixels.dtype.itemsize < 2 or pixels.ndim != 2:
                raise PhotoError(f"{path}: a depth PNG must be 16-bit grey in millimetres, got {pixels.dtype} "
                                 f"with shape {pixels.shape}")
            depth = pixels.astype(np.float64) / 1000.0
    except PhotoError:
        raise
    except Exception as e:  # noqa: BLE001 - any unreadable depth file is one line
        raise PhotoError(f"{path}: not a readable depth image ({type(e).__name__}: {e})") from None
    if depth.ndim == 3 and depth.shape[2] == 1:
        depth = depth[..., 0]
    if depth.ndim != 2:
        raise PhotoError(f"{path}: depth must be one channel, got shape {depth.shape}")
    return np.where(np.isfinite(depth) & (depth > 0), depth, 0.0).astype(np.float32)


@dataclass(frozen=True)
class Intrinsics:
    K: np.ndarray | None        # 3x3 pixels, for the photos' size; None: from fov_x_deg and each photo's size
    fov_x_deg: float | None
    baseline: float | None      # m, for stereo pairs
    size: tuple[int, int] | None   # the size K was given for

    def for_size(self, width: int, height: int, where: Path) -> np.ndarray:
        if self.K is None:
            return intrinsics(width, height, self.fov_x_deg)
        if self.size is not None and self.size != (width, height):
            raise PhotoError(f"{where}: is {width}x{height}, the intrinsics are for {self.size[0]}x{self.size[1]}")
        return self.K


def read_intrinsics(path: Path | None, fov_deg: float | None, baseline: float | None) -> Intrinsics:
    """K from a JSON file ({"K": 3x3} as in camera.json, or {"fx", "fy", "cx", "cy"}; optional "width",
    "height", "baseline"), or a horizontal field of view; one of the two is required."""
    if path is None:
        if fov_deg is None:
            raise PhotoError("missing intrinsics: give --intrinsics K.json or --fov DEG")
        if not 0 < fov_deg < 180:
            raise PhotoError(f"--fov: expected degrees in (0, 180), got {fov_deg}")
        return Intrinsics(None, fov_deg, baseline, None)
    try:
        data = json.loads(Path(path).read_text())
    except OSError as e:
        raise PhotoError(f"{path}: cannot be read ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise PhotoError(f"{path}: not valid JSON: {e}") from None
    if not isinstance(data, dict):
        raise PhotoError(f"{path}: expected a JSON object with K (3x3) or fx, fy, cx, cy")
    try:
        if "K" in data:
            K = np.asarray(data["K"], dtype=np.float64)
            if K.shape != (3, 3):
                raise ValueError(f"K: expected 3x3, got shape {K.shape}")
        else:
            missing = [k for k in ("fx", "fy", "cx", "cy") if k not in data]
            if missing:
                raise ValueError(f"{missing[0]}: missing (expected K, or fx, fy, cx, cy)")
            K = np.array([[data["fx"], 0, data["cx"]], [0, data["fy"], data["cy"]], [0, 0, 1]], dtype=np.float64)
        if not (np.isfinite(K).all() and K[0, 0] > 0 and K[1, 1] > 0):
            raise ValueError("K: focal lengths must be finite and > 0")
        size = (int(data["width"]), int(data["height"])) if "width" in data and "height" in data else None
        b = data.get("baseline", baseline)
        if b is not None and not (isinstance(b, (int, float)) and b > 0 and math.isfinite(b)):
            raise ValueError(f"baseline: expected metres > 0, got {b!r}")
    except (TypeError, ValueError) as e:
        raise PhotoError(f"{path}: {e}") from None
    return Intrinsics(K, None, None if b is None else float(b), size)


def linear(srgb: np.ndarray) -> np.ndarray:
    """8-bit sRGB -> linear float32 in [0, 1] (the inverse of scene_dir.imageio.to_srgb8 before exposure)."""
    x = srgb.astype(np.float64) / 255.0
    return np.where(x <= 0.04045, x / 12.92, ((x + 0.055) / 1.055) ** 2.4).astype(np.float32)
