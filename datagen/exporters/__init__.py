"""Exporters: scene directories -> the layouts other people's training code reads (see docs/formats.md).
base.py holds what they share (ExportError, the split of scans, planning and staged writes); then one module
per format (mvsnet, sceneflow, crestereo, bop, mono, completion, pointcloud). They read scene directories
through `scene_dir`; bop also reads object geometry from `assets` and `geometry`. Never the renderer."""
