"""AssetEntry: what `asset.json` in a library entry records (metadata only; arrays live in .npz and .png beside it)."""
from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

MATERIAL_CLASS_NAMES = {"diffuse": 1, "specular": 2, "transparent": 3, "soft_plastic": 4, "hard_plastic": 5}
Units = Literal["auto", "m", "cm", "mm"]
Quality = Literal["fast", "default", "fine"]


class Model(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ImportOptions(Model):
    """Everything that changes what an import produces; part of the cache key."""

    category: str | None = None                 # None: from the file's folder name
    units: Units = "auto"
    up: Literal["z", "y"] = "z"
    target_size: float | None = Field(None, gt=0)   # rescale so the largest extent is this (m); wins over units
    license: str = "unknown"
    material_class: Literal["auto", "diffuse", "specular", "transparent", "soft_plastic", "hard_plastic"] = "auto"
    triangle_budget: int = Field(10000, ge=100)
    texture_cap: int = Field(2048, ge=16)       # longest texture side after downscaling (px)
    collision: Literal["coacd", "hull"] = "coacd"
    collision_quality: Quality = "default"
    density: float | None = Field(None, gt=0)    # kg/m^3; None: by category
    tags: tuple[str, ...] = ()


class PartRecord(Model):
    name: str
    triangles: int
    texture: str | None = None                  # file name under textures/
    texture_size: tuple[int, int] | None = None  # (width, height) as stored
    vertex_colors: bool = False
    base_color: tuple[float, float, float]
    opacity: float = 1.0
    material_class: int | None = None


class MassRecord(Model):
    mass: float
    density: float
    volume: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]
    axes: tuple[tuple[float, float, float], ...]   # rows = principal axes in asset coordinates


class AssetEntry(Model):
    asset_id: str
    category: str
    tags: tuple[str, ...] = ()
    source: str                                 # file as given (not used to render)
    source_sha256: str
    license: str
    import_key: str                             # hash of source bytes + options + importer version
    options: ImportOptions
    units: str                                  # what the file's units were taken to be
    source_to_asset: tuple[tuple[float, float, float, float], ...]   # 4x4: file coordinates -> asset (m, z up)
    dimensions: tuple[float, float, float]      # bounding box extents (m)
    bounds: tuple[tuple[float, float, float], tuple[float, float, float]]
    triangles_source: int
    triangles_render: int
    parts: tuple[PartRecord, ...]
    collision_method: str
    collision_hulls: int
    mass: MassRecord
    default_material_class: int
    repairs: dict[str, int] = Field(default_factory=dict)
    flags: tuple[str, ...] = ()                 # fallbacks a person should know about (missing texture, ...)
    importer_version: str
