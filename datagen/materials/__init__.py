"""Materials as data and numpy: drawing records from a family (families.py), the built-in looks (looks.py),
procedural textures (textures.py) and light / camera spectra (spectra.py). Imports only `recipe` and `spec`;
turning records into Mitsuba BSDFs is `render`'s job."""
