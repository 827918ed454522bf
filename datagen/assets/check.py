"""`datagen assets check`: re-validate every library entry against what rendering and physics need."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from datagen.assets.errors import AssetError
from datagen.assets.storage import ENTRY_FILE, _load, read_entry


def check_entry(folder: Path) -> list[str]:
    """Problems of one entry folder (empty list = usable)."""
    try:
        entry = read_entry(folder)
        stored = _load.__wrapped__(folder.resolve(), entry.import_key)   # bypass the cache: read the files again
    except AssetError as e:
        return [str(e)]
    problems = []
    where = f"{folder / ENTRY_FILE}"
    if entry.asset_id != folder.name:
        problems.append(f"{where}: asset_id {entry.asset_id!r} differs from its folder name {folder.name!r}")
    if len(stored.parts) != len(entry.parts) or not stored.parts:
        problems.append(f"{where}: parts: {len(entry.parts)} recorded, {len(stored.parts)} stored")
    for k, (part, rec) in enumerate(zip(stored.parts, entry.parts)):
        key = f"{where}: parts[{k}]"
        n = len(part.vertices)
        if part.faces.size == 0 or part.faces.min() < 0 or part.faces.max() >= n:
            problems.append(f"{key}: face indices out of range for {n} vertices")
        if len(part.faces) != rec.triangles:
            problems.append(f"{key}.triangles: {rec.triangles} recorded, {len(part.faces)} stored")
        if not np.isfinite(part.vertices).all():
            problems.append(f"{key}: non-finite vertices")
        lengths = np.linalg.norm(part.normals, axis=1) if part.normals is not None else np.zeros(0)
        if part.normals is None or len(part.normals) != n or not np.all(np.abs(lengths - 1) < 1e-3):
            problems.append(f"{key}: vertex normals missing, non-finite or not unit length")
        if part.uv is not None and (len(part.uv) != n or not np.isfinite(part.uv).all()):
            problems.append(f"{key}: texture coordinates missing or non-finite")
        if rec.texture:
            file = stored.texture_files[k]
            try:
                with Image.open(file) as img:
                    img.verify()
                    size = img.size
                if rec.texture_size and tuple(size) != tuple(rec.texture_size):
                    problems.append(f"{key}.texture_size: {rec.texture_size} recorded, {size} on disk")
            except (OSError, SyntaxError) as e:
                problems.append(f"{key}.texture: {file} unreadable ({e})")
            if part.uv is None:
                problems.append(f"{key}.texture: a texture but no texture coordinates")
    if not stored.hulls or any(len(h) < 4 or not np.isfinite(h).all() for h in stored.hulls):
        problems.append(f"{where}: collision hulls missing or degenerate")
    if len(stored.hulls) != entry.collision_hulls:
        problems.append(f"{where}: collision_hulls: {entry.collision_hulls} recorded, {len(stored.hulls)} stored")
    if entry.mass.mass <= 0 or min(entry.mass.inertia) <= 0:
        problems.append(f"{where}: mass: mass and inertia must be positive")
    if min(entry.dimensions) <= 0 and max(entry.dimensions) <= 0:
        problems.append(f"{where}: dimensions: zero size")
    return problems


def check_library(library: Path) -> dict[str, list[str]]:
    """Problems by entry folder name, for every entry in the library."""
    if not library.is_dir():
        return {}
    return {f.parent.name: check_entry(f.parent) for f in sorted(library.glob(f"*/{ENTRY_FILE}"))
            if not f.parent.name.startswith(".")}
