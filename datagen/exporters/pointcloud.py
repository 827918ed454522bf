"""`datagen export pointcloud`: per scene one labelled PLY (world frame, metres) of the surface points every
view sees (`visible` 1, from depth) and, where depth_back was written, the back surfaces where its rays leave
each object (`visible` 0): x y z float32, instance semantic uint16, material view visible uint8."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from datagen import durable
from datagen.geometry.cameras import backproject
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import checked_scene_json, complete_scenes, load_view

FIELDS = [("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("instance", "<u2"), ("semantic", "<u2"), ("material", "u1"),
          ("view", "u1"), ("visible", "u1")]
PLY_TYPES = {"<f4": "float", "<u2": "ushort", "u1": "uchar"}


def ply_bytes(points: np.ndarray) -> bytes:
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(points)}",
              *(f"property {PLY_TYPES[t]} {name}" for name, t in FIELDS), "end_header"]
    return ("\n".join(header) + "\n").encode() + points.tobytes()


def scene_points(scene: Path, stride: int = 1) -> np.ndarray:
    out = []
    for k, name in enumerate(checked_scene_json(scene)["views"]):
        view = load_view(scene, name)
        semantic = read_png(scene / name / schema.SEMANTIC)
        layers = [(view.depth, 1)]
        back_path = scene / name / schema.DEPTH_BACK
        if back_path.is_file():
            back = read_exr(back_path)["Z"]
            layers.append((np.where(back > view.depth + 1e-6, back, 0.0), 0))   # zero-thickness pixels add nothing
        for depth, visible in layers:
            xyz, v, u = backproject(depth, view.K, view.world_to_camera)
            xyz, v, u = xyz[::stride], v[::stride], u[::stride]
            rec = np.zeros(len(xyz), dtype=FIELDS)
            rec["x"], rec["y"], rec["z"] = xyz.T
            rec["instance"], rec["semantic"], rec["material"] = view.instance[v, u], semantic[v, u], view.material[v, u]
            rec["view"], rec["visible"] = k, visible
            out.append(rec)
    return np.concatenate(out) if out else np.zeros(0, dtype=FIELDS)


def export_pointclouds(root: Path, out: Path, stride: int = 1) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    durable.recover(out)   # temp files of a killed export
    paths = []
    for scene in complete_scenes(root):
        path = out / f"{scene.name}.ply"
        durable.write_bytes(path, ply_bytes(scene_points(scene, stride)))
        paths.append(path)
    return paths
