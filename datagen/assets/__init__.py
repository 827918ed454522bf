"""Assets: the catalog recipes draw from, and the import pipeline that fills the user's library."""
from datagen.assets.catalog import SCENERY_CLASSES, Catalog, load_catalog
from datagen.assets.catalog_item import PRIMITIVES, CatalogItem
from datagen.assets.errors import AssetError
from datagen.assets.parts import Part
from datagen.assets.primitives import primitive_part
from datagen.assets.storage import StoredAsset, cache_dir, library_dir

__all__ = ["PRIMITIVES", "SCENERY_CLASSES", "AssetError", "Catalog", "CatalogItem", "Part", "StoredAsset",
           "cache_dir", "library_dir", "load_catalog", "primitive_part"]
