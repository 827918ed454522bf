"""`datagen verify DIR` and `datagen stats DIR`: prove a dataset right, and say what it holds."""
from __future__ import annotations

import time
from pathlib import Path

import click

from datagen.assets import load_catalog
from datagen.checks.preview import write_previews
from datagen.checks.stats import write_stats
from datagen.checks.verify import scene_dirs, verify_scene
from datagen.cli.options import LIBRARY_OPTION, setup_backend
from datagen.geometry.overlap import MAX_PENETRATION
from datagen.render.recast import scene_recaster
from datagen.scene_dir.reader import SceneFileError


@click.command()
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--no-physics", is_flag=True, help="skip re-simulating the recorded poses (needs the scenes' assets)")
@click.option("--no-recast", is_flag=True,
              help="skip re-casting a sample of pixels against the scene rebuilt from scene.json (needs Mitsuba "
                   "and the scenes' assets)")
@click.option("--overlap", is_flag=True,
              help="also check that the render meshes of items, containers and the floor interpenetrate by at most "
                   f"{1000 * MAX_PENETRATION:.0f} mm (needs the scenes' assets; about 0.5-2 s per scene)")
@click.option("--variant", default=None, help="Mitsuba variant for the re-cast (default: cuda, else llvm, else scalar)")
@LIBRARY_OPTION
def verify(directory, no_physics, no_recast, overlap, variant, library):
    """Check every scene of DIRECTORY; print each failure; exit 1 if any scene fails."""

    scenes = scene_dirs(directory)
    if not scenes:
        raise click.ClickException(f"{directory}: no scene directories (scenes/NNNNNN/)")
    catalog = None if no_physics and no_recast and not overlap else load_catalog(library)
    recaster = None
    if not no_recast:
        setup_backend(variant)
        recaster = scene_recaster(catalog)
    failed, t0 = 0, time.perf_counter()
    for scene in scenes:
        findings = verify_scene(scene, None if no_physics else catalog, recaster, catalog if overlap else None)
        failed += bool(findings)
        for finding in findings:
            click.echo(str(finding))
    seconds = time.perf_counter() - t0
    click.echo(f"{len(scenes)} scene(s) verified, {failed} failed ({seconds / len(scenes):.2f} s/scene)")
    if failed:
        raise SystemExit(1)


@click.command()
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="where stats.json and stats.png go (default: DIRECTORY)")
def stats(directory, out):
    """Counts per class, material and barrier type, depth range, pixel shares, histograms (stats.png)."""
    try:
        result, json_path, png_path = write_stats(directory, out)
    except SceneFileError as e:
        raise click.ClickException(str(e)) from None
    click.echo(f"{result['scenes']} scene(s), {result['views']} view(s); depth {result['depth_range_m'][0]:.3f}-"
               f"{result['depth_range_m'][1]:.3f} m; transparent pixels {100 * result['pixel_share_transparent']:.1f} %, "
               f"barrier pixels {100 * result['pixel_share_barrier']:.1f} %")
    for key in ("items_per_material_class", "items_per_material_family", "barriers_per_type"):
        click.echo(f"  {key}: {result[key]}")
    click.echo(f"wrote {json_path} and {png_path}")


@click.command()
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
def preview(directory):
    """Write a contact sheet per scene to DIR/previews/{index}.png (RGB, depth, instance, material)."""
    try:
        paths = write_previews(directory)
    except SceneFileError as e:
        raise click.ClickException(str(e)) from None
    click.echo(f"{len(paths)} preview(s) in {directory / 'previews'}")


