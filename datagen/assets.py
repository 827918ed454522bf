"""Asset catalog and mesh loading: trimesh in, clean float32 arrays out (for Mitsuba and PyBullet alike)."""
from __future__ import annotations

import functools
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
import yaml

log = logging.getLogger("datagen.assets")

CATALOG_FILE = Path(__file__).resolve().parent.parent / "assets" / "catalog.yaml"
SCENERY_CLASSES = ("background", "floor", "tote", "light")   # semantic ids 0..3; asset categories follow
PRIMITIVES = ("box", "sphere", "cylinder")


class AssetError(ValueError):
    pass


@dataclass(frozen=True)
class CatalogEntry:
    asset_id: str
    category: str
    source: str                 # pybullet_data | procedural
    path: str | None = None     # relative to the source's root
    primitive: str | None = None

    def file(self) -> Path:
        if self.source == "pybullet_data":
            import pybullet_data

            return Path(pybullet_data.getDataPath()) / self.path
        raise AssetError(f"asset {self.asset_id!r} has no file (source {self.source})")


@dataclass(frozen=True)
class Catalog:
    entries: dict[str, CatalogEntry]

    def resolve_pool(self, pool: tuple[str, ...], where: str = "objects.pool") -> tuple[str, ...]:
        """Asset ids named by a recipe pool: ids, 'category:NAME' or '*' for all; errors name the entry."""
        ids: list[str] = []
        for k, name in enumerate(pool):
            if name == "*":
                found = list(self.entries)
            elif name.startswith("category:"):
                found = [a for a, e in self.entries.items() if e.category == name.split(":", 1)[1]]
            else:
                found = [name] if name in self.entries else []
            if not found:
                raise AssetError(f"{where}[{k}]: no asset matches {name!r}; known ids: {', '.join(sorted(self.entries))}; "
                                 f"categories: {', '.join(self.categories())}")
            ids.extend(a for a in found if a not in ids)
        return tuple(sorted(ids))

    def categories(self) -> tuple[str, ...]:
        return tuple(sorted({e.category for e in self.entries.values()}))

    def semantic_classes(self) -> dict[str, str]:
        """Stable class table: scenery first, then every catalog category in sorted order."""
        names = SCENERY_CLASSES + self.categories()
        return {str(i): n for i, n in enumerate(names)}

    def semantic_id(self, category: str) -> int:
        return (SCENERY_CLASSES + self.categories()).index(category)


def load_catalog(path: Path = CATALOG_FILE) -> Catalog:
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise AssetError(f"{path}: asset catalog not found") from None
    entries = {}
    for asset_id, e in (data or {}).get("assets", {}).items():
        if not isinstance(e, dict) or "category" not in e or e.get("source") not in ("pybullet_data", "procedural"):
            raise AssetError(f"{path}: assets.{asset_id}: expected {{source: pybullet_data|procedural, category: ...}}")
        if e["source"] == "procedural" and e.get("primitive") not in PRIMITIVES:
            raise AssetError(f"{path}: assets.{asset_id}.primitive: expected one of {PRIMITIVES}")
        if e["source"] == "pybullet_data" and not e.get("path"):
            raise AssetError(f"{path}: assets.{asset_id}.path: required for pybullet_data assets")
        entries[asset_id] = CatalogEntry(asset_id, e["category"], e["source"], e.get("path"), e.get("primitive"))
    if not entries:
        raise AssetError(f"{path}: assets: the catalog lists no assets")
    return Catalog(entries)


@dataclass(frozen=True)
class MeshData:
    """A cleaned triangle mesh in catalog coordinates (before scale)."""

    vertices: np.ndarray        # (N, 3) float64
    faces: np.ndarray           # (M, 3) uint32
    normals: np.ndarray         # (N, 3) float32, unit

    @property
    def bounds(self) -> np.ndarray:
        return np.stack([self.vertices.min(0), self.vertices.max(0)])

    @property
    def max_extent(self) -> float:
        b = self.bounds
        return float((b[1] - b[0]).max())


def clean_mesh(mesh: trimesh.Trimesh, source: str = "mesh") -> MeshData:
    """Drop NaN vertices and degenerate faces, merge duplicates, recompute unit vertex normals from faces."""
    mesh = mesh.copy()
    finite = np.isfinite(mesh.vertices).all(axis=1)
    if not finite.all():
        mesh.update_vertices(finite)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.merge_vertices()
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise AssetError(f"{source}: no usable triangles after cleaning")
    normals = np.asarray(mesh.vertex_normals, dtype=np.float64)   # recomputed from faces: file normals are not trusted
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(length > 1e-12, normals / np.maximum(length, 1e-12), [0.0, 0.0, 1.0])
    return MeshData(np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.uint32),
                    normals.astype(np.float32))


@functools.lru_cache(maxsize=64)
def load_mesh(entry: CatalogEntry) -> MeshData:
    path = entry.file()
    if not path.is_file():
        raise AssetError(f"asset {entry.asset_id!r}: mesh file {path} not found")
    try:
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as e:  # noqa: BLE001 - any reader failure is a bad asset
        raise AssetError(f"asset {entry.asset_id!r}: cannot read {path}: {e}") from e
    return clean_mesh(mesh, f"asset {entry.asset_id!r} ({path.name})")


def primitive_mesh(primitive: str, size: tuple[float, float, float]) -> MeshData:
    """Triangle mesh of a procedural primitive, centred at its origin, with full extents `size`."""
    if primitive == "box":
        mesh = trimesh.creation.box(extents=size)
    elif primitive == "cylinder":
        mesh = trimesh.creation.cylinder(radius=size[0] / 2, height=size[2], sections=64)
    elif primitive == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=4, radius=size[0] / 2)
    else:
        raise AssetError(f"unknown primitive {primitive!r}")
    return clean_mesh(mesh, primitive)
