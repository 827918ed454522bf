"""Samplers, one module per domain (tote.py, shelf.py, tabletop.py), each registered under the recipe's `layout`
name (base.py); scene.py draws a whole SceneSpec before physics: the domain's layout, then floor, lights,
cameras and render settings, from the scene's seeded streams; items.py, cameras.py, lighting.py and crops.py are
what domains share. Imports `recipe`, `spec`, `assets`, `geometry` and `materials`; never `physics` or `render`.
Every module here is imported with the package, so a domain registers itself by existing."""
import importlib
import pkgutil

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")
