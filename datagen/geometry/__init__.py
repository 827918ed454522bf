"""Shapes in numbers: camera matrices (cameras.py), rigid transforms (transforms.py), an object's render and
collision geometry (objects.py, box.py), static SDF models (sdf.py), barriers and packaging meshes (barriers.py,
packaging.py), depth inside rendered solids (solids.py) and the render meshes' interpenetration (overlap.py). Imports `recipe`, `spec` and `assets`; never the renderer."""
