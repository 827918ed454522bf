"""PFM depth maps as MVSNet-family loaders read them: `Pf`, `W H`, a negative scale (little-endian), then
float32 rows from the bottom of the image to the top."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np


def pfm_bytes(depth: np.ndarray) -> bytes:
    depth = np.asarray(depth, dtype="<f4")
    if depth.ndim != 2:
        raise ValueError(f"a depth PFM holds one channel, got shape {depth.shape}")
    h, w = depth.shape
    return f"Pf\n{w} {h}\n-1.0\n".encode() + np.ascontiguousarray(np.flipud(depth)).tobytes()


def read_pfm(path: Path) -> np.ndarray:
    """Read back the way MVSFormer's and IterMVS's data_io.read_pfm do (header regex, flipud)."""
    with open(path, "rb") as f:
        header = f.readline().decode().rstrip()
        if header not in ("Pf", "PF"):
            raise ValueError(f"{path}: not a PFM file (header {header!r})")
        dims = re.match(r"^(\d+)\s(\d+)\s$", f.readline().decode())
        if not dims:
            raise ValueError(f"{path}: malformed PFM size line")
        w, h = map(int, dims.groups())
        scale = float(f.readline().decode().rstrip())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if header == "PF" else 1
    return np.flipud(data.reshape(h, w, channels) if channels == 3 else data.reshape(h, w)).astype(np.float32)
