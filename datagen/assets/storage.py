"""Where assets live on disk, and how an entry folder is written (atomically and durably) and read back."""
from __future__ import annotations

import functools
import os
import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from datagen import durable
from datagen.assets.collision import reduced_hull
from datagen.assets.entry import AssetEntry
from datagen.assets.errors import AssetError
from datagen.assets.parts import Part

LIBRARY_ENV = "DATAGEN_ASSET_LIBRARY"
CACHE_ENV = "DATAGEN_CACHE"
ENTRY_FILE = "asset.json"


def library_dir(explicit: str | Path | None = None) -> Path:
    """--library, else $DATAGEN_ASSET_LIBRARY, else the per-user data folder (~/.local/share/datagen/assets)."""
    if explicit:
        return Path(explicit).expanduser()
    if os.environ.get(LIBRARY_ENV):
        return Path(os.environ[LIBRARY_ENV]).expanduser()
    import platformdirs

    return Path(platformdirs.user_data_dir("datagen")) / "assets"


def cache_dir() -> Path:
    """$DATAGEN_CACHE, else the per-user cache folder: generated bundled assets and collision models."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV]).expanduser()
    import platformdirs

    return Path(platformdirs.user_cache_dir("datagen"))


@dataclass(frozen=True)
class StoredAsset:
    """An entry read back for rendering and physics: parts with texture files, hulls, mass."""

    entry: AssetEntry
    folder: Path
    parts: tuple[Part, ...]           # texture=None: Mitsuba reads the PNG at texture_files[k]
    texture_files: tuple[Path | None, ...]
    hulls: tuple[np.ndarray, ...]     # convex hull vertices in asset coordinates

    @functools.cached_property
    def physics_hulls(self) -> tuple[np.ndarray, ...]:
        """The hulls PyBullet collides: each cut to PHYSICS_HULL_VERTICES, once per process (stored assets are
        cached). Uniform scaling commutes with the cut, so scaled items need no new one."""
        return tuple(reduced_hull(h) for h in self.hulls)


def write_entry(folder: Path, entry: AssetEntry, parts: list[Part], textures: dict[int, bytes],
                hulls: list[np.ndarray]) -> None:
    """Write the entry folder next to its final place, fsync it and swap it in (durable.replace_dir: an earlier
    entry is replaced in one step, or moved aside first where the filesystem cannot swap; then durable.recover,
    which the importer and the catalog run first, puts it back if a crash came before the new one landed)."""
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = durable.temp_path(folder)
    (tmp / "textures").mkdir(parents=True)
    try:
        arrays = {}
        for k, p in enumerate(parts):
            arrays[f"p{k}_vertices"] = p.vertices.astype(np.float64)
            arrays[f"p{k}_faces"] = p.faces.astype(np.uint32)
            arrays[f"p{k}_normals"] = p.normals.astype(np.float32)
            if p.uv is not None:
                arrays[f"p{k}_uv"] = p.uv.astype(np.float32)
            if p.colors is not None:
                arrays[f"p{k}_colors"] = p.colors.astype(np.float32)
        np.savez_compressed(tmp / "render.npz", **arrays)
        np.savez_compressed(tmp / "collision.npz", **{f"hull{k}": h for k, h in enumerate(hulls)})
        for k, data in textures.items():
            (tmp / "textures" / entry.parts[k].texture).write_bytes(data)
        (tmp / ENTRY_FILE).write_text(entry.model_dump_json(indent=1) + "\n")
        durable.replace_dir(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def read_entry(folder: Path) -> AssetEntry:
    path = folder / ENTRY_FILE
    try:
        return AssetEntry.model_validate_json(path.read_text())
    except FileNotFoundError:
        raise AssetError(f"{path}: not found") from None
    except ValueError as e:
        raise AssetError(f"{path}: not a valid asset entry: {e}") from None


@functools.lru_cache(maxsize=128)
def _load(folder: Path, import_key: str) -> StoredAsset:
    entry = read_entry(folder)
    if entry.import_key != import_key:
        raise AssetError(f"{folder / ENTRY_FILE}: import_key changed on disk while in use")
    try:
        with np.load(folder / "render.npz") as data:
            parts = []
            for k, rec in enumerate(entry.parts):
                get = lambda name: data[f"p{k}_{name}"] if f"p{k}_{name}" in data.files else None  # noqa: E731
                parts.append(Part(name=rec.name, vertices=data[f"p{k}_vertices"], faces=data[f"p{k}_faces"].astype(np.int64),
                                  normals=data[f"p{k}_normals"], uv=get("uv"), colors=get("colors"),
                                  base_color=rec.base_color, opacity=rec.opacity, material_class=rec.material_class))
        with np.load(folder / "collision.npz") as data:
            hulls = tuple(data[f"hull{k}"] for k in range(len(data.files)))
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as e:   # a truncated .npz is a BadZipFile
        raise AssetError(f"{folder}: asset arrays unreadable ({e}); re-import it") from None
    textures = tuple((folder / "textures" / r.texture) if r.texture else None for r in entry.parts)
    return StoredAsset(entry, folder, tuple(parts), textures, hulls)


def load_stored(folder: Path) -> StoredAsset:
    return _load(Path(folder).resolve(), read_entry(folder).import_key)
