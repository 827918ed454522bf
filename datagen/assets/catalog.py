"""The catalog: bundled defaults (assets/catalog.yaml, generated on first use into the cache) plus the user's
asset library. Recipes pick assets by id, 'category:NAME', 'tag:NAME', 'origin:NAME' or '*' (every entry not tagged `by_name`:
the products, bundled and scanned; pybullet's blobs and the analytic shapes are picked by name)."""
from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import yaml

from datagen import durable
from datagen.assets.bundled import bundled_items
from datagen.assets.catalog_item import CatalogItem
from datagen.assets.errors import AssetError
from datagen.assets.storage import ENTRY_FILE, StoredAsset, library_dir, load_stored, read_entry

log = logging.getLogger("datagen.assets")

BUNDLED_CATALOG = Path(__file__).resolve().parent.parent.parent / "assets" / "catalog.yaml"
SCENERY_CLASSES = ("background", "floor", "tote", "light", "shelf", "elastic_band", "table", "soft_packaging",
                   "hard_packaging")   # semantic ids 0..8; asset categories follow
BY_NAME = "by_name"      # tag of entries "*" leaves out


@dataclass(frozen=True)
class Catalog:
    entries: dict[str, CatalogItem]
    library: Path | None = None

    def resolve_pool(self, pool: tuple[str, ...], where: str = "objects.pool") -> tuple[str, ...]:
        """Asset ids named by a recipe pool; an entry that matches nothing is an error naming it."""
        ids: list[str] = []
        for k, name in enumerate(pool):
            if name == "*":
                found = [a for a, e in self.entries.items() if BY_NAME not in e.tags]
            elif name.startswith("category:"):
                found = [a for a, e in self.entries.items() if e.category == name.split(":", 1)[1]]
            elif name.startswith("tag:"):
                found = [a for a, e in self.entries.items() if name.split(":", 1)[1] in e.tags]
            elif name.startswith("origin:"):
                found = [a for a, e in self.entries.items() if e.origin == name.split(":", 1)[1]]
            else:
                found = [name] if name in self.entries else []
            if not found and name == "origin:library":
                raise AssetError(f"{where}[{k}]: no asset matches {name!r}: the asset library {self.library} holds "
                                 "no asset yet; import scans into it first (`datagen assets import FILES` or "
                                 "`--manifest TABLE.tsv`; docs/assets.md)")
            if not found:
                raise AssetError(f"{where}[{k}]: no asset matches {name!r}; categories: {', '.join(self.categories())}; "
                                 f"{len(self.entries)} ids (see `datagen assets list`)")
            ids.extend(a for a in found if a not in ids)
        return tuple(sorted(ids))

    def categories(self) -> tuple[str, ...]:
        return tuple(sorted({e.category for e in self.entries.values()}))

    def semantic_classes(self) -> dict[str, str]:
        """Stable class table: scenery first, then every catalog category in sorted order."""
        return {str(i): n for i, n in enumerate(SCENERY_CLASSES + self.categories())}

    def semantic_id(self, category: str) -> int:
        return (SCENERY_CLASSES + self.categories()).index(category)

    def item(self, asset_id: str, where: str = "asset") -> CatalogItem:
        if asset_id not in self.entries:
            raise AssetError(f"{where}: asset {asset_id!r} is not in the catalog (library {self.library})")
        return self.entries[asset_id]

    def prepare(self, asset_ids: tuple[str, ...]) -> None:
        """Build missing bundled entries and read every stored one now, so a bad asset fails before rendering."""
        for asset_id in asset_ids:
            if self.item(asset_id).folder is not None:
                self.stored(asset_id)

    def stored(self, asset_id: str) -> StoredAsset:
        """Meshes, textures, hulls and mass of a non-primitive asset (bundled ones are built on first use)."""
        item = self.item(asset_id)
        if item.folder is None:
            raise AssetError(f"asset {asset_id!r} is a primitive and has no stored meshes")
        if item.materialise is not None:
            item.materialise()
        return load_stored(item.folder)


def _bundled_items(path: Path) -> dict[str, CatalogItem]:
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except FileNotFoundError:
        raise AssetError(f"{path}: bundled asset catalog not found") from None
    return bundled_items(data, path)


def _library_items(lib: Path) -> dict[str, CatalogItem]:
    items = {}
    if not lib.is_dir():
        return items
    durable.recover(lib)   # an import killed while replacing an entry: put the old one back before listing
    for entry_file in sorted(lib.glob(f"*/{ENTRY_FILE}")):
        folder = entry_file.parent
        if folder.name.startswith("."):
            continue
        entry = read_entry(folder)
        items[entry.asset_id] = CatalogItem(entry.asset_id, entry.category, entry.tags, "library", folder=folder)
    return items


def load_catalog(library: str | Path | None = None, bundled: Path = BUNDLED_CATALOG, include_bundled: bool = True) -> Catalog:
    """Bundled defaults plus the library (--library, $DATAGEN_ASSET_LIBRARY or the per-user folder)."""
    lib = library_dir(library)
    entries = _bundled_items(bundled) if include_bundled else {}
    for asset_id, item in _library_items(lib).items():
        if asset_id in entries:
            log.warning("library asset %r (%s) hides the bundled asset of the same id", asset_id, item.folder)
        entries[asset_id] = item
    if not entries:
        raise AssetError(f"no assets: {bundled} lists none and the library {lib} is empty")
    return Catalog(entries, lib)
