"""Rigid-body settling on PyBullet (settle.py): a SceneSpec in, the same spec with resting poses out. Imports
`recipe`, `spec`, `assets`, `geometry` and `scene_dir` (atomic cache writes); never the renderer."""
