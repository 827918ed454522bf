"""`make gallery`: render 6 default scenes (2 shelf, 2 tabletop, 2 tote) small and write docs/gallery/: per scene
NAME.png (the reference view's rgb) and NAME-strip.png (rgb, rgb without the barrier where the scene has one,
depth; half size), reduced to 256 colours so the committed PNGs stay small.
Usage: python tools/gallery.py [--out out/gallery] [--docs docs/gallery] [--resolution 320x256] [--spp 16]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from datagen.checks.preview import colour_depth
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.reader import complete_scenes

ROOT = Path(__file__).resolve().parents[1]
RECIPES = ("shelf", "tabletop", "tote")
SCENES = 2


def small_png(pixels: np.ndarray, path: Path) -> None:
    Image.fromarray(pixels).quantize(256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
        path, optimize=True)


def strip(vdir: Path) -> np.ndarray:
    tiles = [read_png(vdir / schema.RGB)[..., :3]]
    if (vdir / schema.RGB_NOBARRIER).is_file():
        tiles.append(read_png(vdir / schema.RGB_NOBARRIER)[..., :3])
    tiles.append(colour_depth(read_exr(vdir / schema.DEPTH)[schema.DEPTH_CHANNEL]))
    h, w = tiles[0].shape[:2]
    half = [np.asarray(Image.fromarray(t).resize((w // 2, h // 2), Image.BILINEAR)) for t in tiles]
    return np.concatenate(half, axis=1)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/gallery")
    ap.add_argument("--docs", default=str(ROOT / "docs" / "gallery"))
    ap.add_argument("--resolution", default="320x256")
    ap.add_argument("--spp", type=int, default=16)
    args = ap.parse_args()
    docs = Path(args.docs)
    docs.mkdir(parents=True, exist_ok=True)
    for name in RECIPES:
        out = Path(args.out) / name
        subprocess.run([sys.executable, "-m", "datagen.cli", "render", "--recipe", str(ROOT / "scenes" / f"{name}.yaml"),
                        "--scenes", str(SCENES), "--resolution", args.resolution, "--spp", str(args.spp),
                        "--out", str(out), "--no-progress"], check=True, cwd=ROOT)
        for scene in complete_scenes(out)[:SCENES]:
            view = json.loads((scene / schema.SCENE_JSON).read_text())["views"][0]
            stem = f"{name}-{scene.name[-2:]}"
            small_png(read_png(scene / view / schema.RGB)[..., :3], docs / f"{stem}.png")
            small_png(strip(scene / view), docs / f"{stem}-strip.png")
            print(f"{docs / stem}.png, {stem}-strip.png")


if __name__ == "__main__":
    main()
