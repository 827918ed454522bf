"""Bundled defaults: pybullet_data meshes and procedural warehouse items, imported into the cache on first use.

Nothing generated is committed: each bundled entry is built by the same importer as user files, under
`cache_dir()/bundled/ID`, and rebuilt only when its definition or the importer changes.
"""
from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

from datagen.assets.catalog_item import PRIMITIVES, CatalogItem
from datagen.assets.entry import ImportOptions
from datagen.assets.errors import AssetError
from datagen.assets.generators.products import product_params
from datagen.assets.generators.registry import CONVEX_KINDS, DEFAULT_ITEMS, GENERATORS, VERSION, generate
from datagen.assets.importer import import_file, import_source
from datagen.assets.storage import cache_dir

PYBULLET_LICENSE = "zlib (pybullet_data, Bullet Physics)"
GENERATED_LICENSE = "CC0-1.0 (procedural, datagen)"


def _pybullet_file(rel: str) -> Path:
    import pybullet_data  # a path module: no physics engine starts

    return Path(pybullet_data.getDataPath()) / rel


def _options(asset_id: str, e: dict, where: str, **defaults) -> ImportOptions:
    known = {"category", "size", "up", "tags", "material_class", "collision", "collision_quality", "density"}
    unknown = set(e) - known - {"source", "path", "primitive", "kind", "params", "item", "products"}
    if unknown:
        raise AssetError(f"{where}: assets.{asset_id}: unknown key(s) {sorted(unknown)}; known: {sorted(known)}")
    fields = {k: e[k] for k in ("category", "up", "material_class", "collision", "collision_quality", "density") if k in e}
    if "size" in e:
        fields["target_size"] = float(e["size"])
    fields["tags"] = tuple(e.get("tags", ())) + ("bundled",)
    return ImportOptions(**{**defaults, **fields})


def _build_pybullet(asset_id: str, rel: str, options: ImportOptions) -> None:
    path = _pybullet_file(rel)
    if not path.is_file():
        raise AssetError(f"bundled asset {asset_id!r}: {path} is missing from the pybullet_data wheel")
    import_file(path, options, cache_dir() / "bundled", asset_id=asset_id)


def _seed(asset_id: str) -> int:
    return int(hashlib.sha256(asset_id.encode()).hexdigest()[:8], 16)   # stable per id, independent of order


def _build_generated(asset_id: str, kind: str, params: dict | None, options: ImportOptions) -> None:
    """Import one generated item; params None: a product of a product line, its sizes drawn from its seed."""
    seed = _seed(asset_id)
    if params is None:
        params = product_params(kind, seed)
    description = json.dumps([kind, params, seed, VERSION], sort_keys=True)
    sha = hashlib.sha256(description.encode()).hexdigest()

    def read():
        item = generate(kind, params, seed)
        return list(item.parts), []

    import_source(read, f"generated:{kind}", sha, options, cache_dir() / "bundled" / asset_id, asset_id)


def _once(build):
    """Materialise at most once per process; the importer itself skips unchanged entries on disk."""
    return functools.lru_cache(maxsize=None)(build)


def bundled_items(data: dict, where: Path) -> dict[str, CatalogItem]:
    items: dict[str, CatalogItem] = {}
    folder = cache_dir() / "bundled"
    for asset_id, e in (data.get("assets") or {}).items():
        if not isinstance(e, dict) or "category" not in e:
            raise AssetError(f"{where}: assets.{asset_id}: expected a mapping with at least `source` and `category`")
        source = e.get("source")
        tags = tuple(e.get("tags", ())) + ("bundled",)
        if source == "primitive":
            if e.get("primitive") not in PRIMITIVES:
                raise AssetError(f"{where}: assets.{asset_id}.primitive: expected one of {PRIMITIVES}")
            items[asset_id] = CatalogItem(asset_id, e["category"], tags, "primitive", primitive=e["primitive"])
        elif source == "pybullet_data":
            if not e.get("path"):
                raise AssetError(f"{where}: assets.{asset_id}.path: required for pybullet_data assets")
            opts = _options(asset_id, e, str(where), license=PYBULLET_LICENSE, units="m", collision_quality="fast")
            build = _once(functools.partial(_build_pybullet, asset_id, e["path"], opts))
            items[asset_id] = CatalogItem(asset_id, e["category"], tags, "bundled", folder=folder / asset_id,
                                          materialise=build)
        elif source == "generated" and "products" in e:
            items.update(_product_line(asset_id, e, str(where), tags, folder))
        elif source == "generated":
            if "item" in e:
                if e["item"] not in DEFAULT_ITEMS:
                    raise AssetError(f"{where}: assets.{asset_id}.item: expected one of {sorted(DEFAULT_ITEMS)}")
                kind, params = DEFAULT_ITEMS[e["item"]]
            else:
                kind, params = e.get("kind"), e.get("params") or {}
            if kind not in GENERATORS:
                raise AssetError(f"{where}: assets.{asset_id}.kind: expected one of {sorted(GENERATORS)}")
            opts = _options(asset_id, e, str(where), license=GENERATED_LICENSE, units="m", collision_quality="fast")
            build = _once(functools.partial(_build_generated, asset_id, kind, dict(params), opts))
            items[asset_id] = CatalogItem(asset_id, e["category"], tags, "bundled", folder=folder / asset_id,
                                          materialise=build)
        else:
            raise AssetError(f"{where}: assets.{asset_id}.source: expected primitive, pybullet_data or generated, "
                             f"got {source!r}")
    return items


def _product_line(line_id: str, e: dict, where: str, tags: tuple[str, ...], folder: Path) -> dict[str, CatalogItem]:
    """`products: N` products of one generator kind, ids LINE_00..: each its own sizes (from the retail size
    table, datagen/assets/generators/products.py) and print, both from a seed derived from its id."""
    kind, count = e.get("kind"), e["products"]
    if kind not in GENERATORS:
        raise AssetError(f"{where}: assets.{line_id}.kind: expected one of {sorted(GENERATORS)}")
    if not isinstance(count, int) or isinstance(count, bool) or not 1 <= count <= 1000:
        raise AssetError(f"{where}: assets.{line_id}.products: expected a whole number 1-1000, got {count!r}")
    if "params" in e or "item" in e:
        raise AssetError(f"{where}: assets.{line_id}: a product line draws its own params; drop params/item")
    collision = "hull" if kind in CONVEX_KINDS else "coacd"
    opts = _options(line_id, {"collision": collision, **e}, where, license=GENERATED_LICENSE, units="m",
                    collision_quality="fast")
    opts = opts.model_copy(update={"tags": opts.tags + ("product",)})
    items = {}
    for k in range(count):
        asset_id = f"{line_id}_{k:02d}"
        build = _once(functools.partial(_build_generated, asset_id, kind, None, opts))
        items[asset_id] = CatalogItem(asset_id, e["category"], tags + ("product",), "bundled",
                                      folder=folder / asset_id, materialise=build)
    return items
