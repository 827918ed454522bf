"""`datagen overlay`: datagen's bands rendered and composited physically over a folder of real photos."""
from __future__ import annotations

import hashlib
import time
from pathlib import Path

import click

from datagen.assets import load_catalog
from datagen.overlay.config import load_overlay
from datagen.overlay.photos import PhotoError, find_shots, read_intrinsics, read_photo
from datagen.overlay.pipeline import overlay_shot
from datagen.recipe.models import RecipeError
from datagen.render.backend import activate
from datagen.scene_dir.writer import is_complete, remove_stale_temps, write_scene

DEFAULT_RECIPE = Path(__file__).resolve().parents[2] / "scenes" / "overlay.yaml"


@click.command()
@click.argument("photos", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--depth", "depth_dir", type=click.Path(exists=True, file_okay=False, path_type=Path),
              help="aligned depth per photo, same stem: 16-bit PNG in mm, EXR or NPY in m")
@click.option("--intrinsics", type=click.Path(dir_okay=False, path_type=Path),
              help='K.json: {"K": 3x3} or fx, fy, cx, cy (optional width, height, baseline)')
@click.option("--fov", type=float, help="horizontal field of view (degrees), instead of --intrinsics")
@click.option("--baseline", type=float, help="m between NAME_left and NAME_right photos of a stereo pair")
@click.option("--recipe", type=click.Path(dir_okay=False, path_type=Path), default=DEFAULT_RECIPE,
              show_default="scenes/overlay.yaml")
@click.option("--per-photo", type=click.IntRange(min=1), default=1, show_default=True,
              help="scenes per photo, each with its own bands")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--spp", type=click.IntRange(min=1), default=None, help="override the recipe's samples per pixel")
@click.option("--variant", default=None, help="Mitsuba variant (default: CUDA, else LLVM, else scalar)")
def overlay(photos, out, depth_dir, intrinsics, fov, baseline, recipe, per_photo, seed, spp, variant):
    """Bands placed in 3D in front of each photo in PHOTOS (at its depth when --depth has it), rendered with datagen's
    band geometry and materials under the recipe's lighting and composited as out = T * photo_blurred + L into
    OUT/scenes/NNNNNN/ (scene index = photo index * per-photo + k). A bad photo is one line; the rest go on; exit 1."""
    try:
        cfg, base = load_overlay(recipe)
        intr = read_intrinsics(intrinsics, fov, baseline)
    except (RecipeError, PhotoError) as e:
        raise click.ClickException(str(e)) from None
    if spp is not None:
        cfg = cfg.model_copy(update={"render": cfg.render.model_copy(update={"spp": spp})})
    shots = find_shots(photos)
    if not shots:
        raise click.ClickException(f"{photos}: no PNG or JPEG photos")
    activate(variant)
    catalog = load_catalog()
    recipe_hash = hashlib.sha256(Path(recipe).read_bytes() + base.digest().encode()).hexdigest()
    if Path(out).is_dir():     # temp dirs a killed run left
        remove_stale_temps(out)
    failed, written, seconds = 0, 0, []
    for i, shot in enumerate(shots):
        indices = [i * per_photo + k for k in range(per_photo)]
        if all(is_complete(out, n) for n in indices):
            continue
        try:
            views = [read_photo(p, depth_dir) for p in shot.paths]
            for n in indices:
                if is_complete(out, n):
                    continue
                started = time.perf_counter()
                write_scene(out, overlay_shot(views, intr, cfg, base, catalog, seed, n, Path(recipe).name, recipe_hash))
                seconds.append(time.perf_counter() - started)
                written += 1
        except PhotoError as e:
            click.echo(f"error: {e}", err=True)
            failed += 1
    mean = f", {sum(seconds) / len(seconds):.1f} s per scene" if seconds else ""
    click.echo(f"{written} overlay scene(s) written to {out}{mean}; {failed} shot(s) failed")
    if failed:
        raise SystemExit(1)
