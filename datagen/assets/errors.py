class AssetError(ValueError):
    """An asset file, catalog entry or library that cannot be used; the message names the file and the key."""
