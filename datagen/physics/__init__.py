"""Rigid-body settling on PyBullet (settle.py): a SceneSpec in, the same spec with resting poses out. Imports
`recipe`, `spec`, `assets` and `geometry` (and `durable` for its cache files); never the renderer."""
