"""OUT/README.md: the conventions a reader of the dataset needs, written once beside the scenes."""
from __future__ import annotations

from pathlib import Path

from datagen import durable

TEXT = """# datagen dataset

Written by datagen {version}. Conventions (they hold for every scene here):

- Units: metres, radians; arrays float32. World frame: z up. The floor is the plane z = floor.height.
- Camera frame: OpenCV (x right, y down, z forward). `camera.json` has K (pixels; pixel (0,0)'s centre at
  (0,0)), `world_to_camera` (4x4 rigid), `width`, `height`.
- `depth.exr` (channel "Z"): planar z-depth in metres along the camera's z axis, from one ray through each
  pixel centre (no averaging across edges). A pixel is valid iff depth > 0; 0 means the ray hit nothing.
- `normal.exr` (channels X Y Z): unit geometric normal of the depth surface in the camera frame, facing the
  camera; 0 0 0 where depth is 0.
- `instance.png` uint16 (0 = none / static scenery; ids listed in scene.json `objects`), `semantic.png`
  uint16 (ids in classes.json), `material.png` uint8 (0 none, 1 diffuse, 2 specular, 3 transparent,
  4 soft plastic, 5 hard plastic).
- `rgb.png`: 8-bit sRGB of tone(exposure x linear radiance) (scene.json `render.exposure`, `render.tone`:
  `clip` clips to [0, 1]; `shoulder` is the identity up to `knee`, then rolls highlights off to white at `white`).
- One folder per view: `cam0`, or `view0` .. `view5` for a multi-view rig (all share K).
- When the recipe asks: `depth_back.exr` (z where the ray leaves the first-hit object; 0 object depth on open
  surfaces), `object_depth.exr` (= depth_back - depth), `depth_sensor.exr` (simulated sensor depth, 0 = hole)
  with `ir_left.png` / `ir_right.png` (its active-stereo pair).
- `scene.json`: the full scene description; object `pose` maps the catalog mesh (after `scale`) to world.
  `datagen rerender scene.json --out DIR` re-renders a scene exactly.
- `runs/*.jsonl`: one line per generated scene (attempts, seconds per stage, failures with reasons).
"""


def write_dataset_readme(out: Path, version: str) -> None:
    path = Path(out) / "README.md"
    if path.exists():
        return
    durable.write_text(path, TEXT.format(version=version))
