"""Assets: the catalog recipes draw from, and the import pipeline that fills the user's library."""
from .catalog import PRIMITIVES, SCENERY_CLASSES, Catalog, CatalogItem, load_catalog
from .errors import AssetError
from .parts import Part
from .primitives import primitive_part
from .storage import StoredAsset, cache_dir, library_dir

__all__ = ["PRIMITIVES", "SCENERY_CLASSES", "AssetError", "Catalog", "CatalogItem", "Part", "StoredAsset",
           "cache_dir", "library_dir", "load_catalog", "primitive_part"]
