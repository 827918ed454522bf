"""Procedural warehouse items, generated rather than committed: items.py (the generators, their parameters and
the default items), meshes.py (mesh pieces and surfaces of revolution with UVs) and labels.py (printed-label
textures). numpy only; imports nothing of datagen's but assets.parts."""
