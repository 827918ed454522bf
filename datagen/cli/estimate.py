"""`datagen estimate`: time, CPU-hours and disk for N scenes of a recipe, from a few scenes rendered here."""
from __future__ import annotations

import json
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import click

from datagen.assets import AssetError, load_catalog
from datagen.cli.options import (HDRI_LIBRARY_OPTION, LIBRARY_OPTION, parse_resolution, parse_variant,
                                 setup_backend)
from datagen.estimate import table
from datagen.estimate.measure import measure
from datagen.estimate.measurement import Size
from datagen.estimate.model import scene_cost, weak_growth
from datagen.estimate.plan import project
from datagen.estimate.worker import SceneFailed
from datagen.layouts.scene import check_recipe
from datagen.recipe.models import RecipeError, load_recipe
from datagen.recipe.resources import DEFAULT_RECIPE, ROOT
from datagen.run.local import default_workers, usable_cores


@click.command()
@click.option("--recipe", "recipe_path", default=None, type=click.Path(dir_okay=False, path_type=Path),
              help=f"recipe YAML (default: {DEFAULT_RECIPE.relative_to(ROOT)} of the datagen checkout)")
@click.option("--scenes", type=click.IntRange(min=1), required=True, help="scenes of the dataset to estimate for")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="worker processes on this machine (default: one per usable core, as render)")
@click.option("--gpus", type=click.IntRange(min=1), default=None,
              help="GPUs, one worker each, at the rate measured on this machine's GPU (refused without one)")
@click.option("--spp", type=click.IntRange(min=1), default=None,
              help="samples per pixel to measure at (overrides the recipe; the recipe's own is extrapolated to)")
@click.option("--resolution", callback=parse_resolution, default=None,
              help="WIDTHxHEIGHT to measure at (overrides the recipe; the recipe's own is extrapolated to)")
@click.option("--variant", callback=parse_variant, default=None,
              help="Mitsuba variant (default: cuda, else llvm, else scalar spectral)")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="dataset seed")
@click.option("--scenes-per-worker", type=click.IntRange(min=1), default=50, show_default=True,
              help="scenes a worker process renders before the run replaces it (each start is a one-off)")
@click.option("--measure", "count", type=click.IntRange(min=2), default=3, show_default=True,
              help="scenes to measure (0..COUNT-1, after scene 0 once as the worker's first: its start-up)")
@click.option("--json", "as_json", is_flag=True, help="print the estimate as JSON")
@LIBRARY_OPTION
@HDRI_LIBRARY_OPTION
def estimate(recipe_path, scenes, workers, gpus, spp, resolution, variant, seed, scenes_per_worker, count, as_json,
             library):
    """Render COUNT (+3) scenes of RECIPE here (in a temp folder, removed after), then print the time, CPU-hours and
    disk for SCENES scenes on --workers processes (or --gpus GPUs), at the measured size and, when --resolution or
    --spp made it smaller, at the recipe's own size."""
    if workers is not None and gpus is not None:
        raise click.UsageError("--workers and --gpus exclude each other: estimate worker processes on this "
                               "machine's cores, or GPUs")
    recipe_path = DEFAULT_RECIPE if recipe_path is None else recipe_path
    try:
        full = load_recipe(recipe_path)
        recipe = full.with_overrides(spp=spp, resolution=resolution)
        check_recipe(recipe, str(recipe_path))
        catalog = load_catalog(library)
        catalog.prepare(catalog.resolve_pool(recipe.objects.pool, where=f"{recipe_path}: objects.pool"))
    except (RecipeError, AssetError) as e:
        raise click.ClickException(str(e)) from None
    backend = setup_backend(variant)
    gpu = gpus is not None
    if gpu and not backend.variant.startswith("cuda"):
        raise click.UsageError(f"--gpus needs a GPU here to measure its rate, and this machine renders with "
                               f"{backend.variant}; estimate CPU workers with --workers")
    try:
        measurement = measure(recipe, Size.of(full), count, seed, library, backend.variant, gpu,
                              say=lambda line: click.echo(line, err=True))
    except (SceneFailed, BrokenProcessPool) as e:
        raise click.ClickException(f"estimate: {e}") from None
    workers = gpus if gpu else workers or default_workers(backend.variant)
    cores = gpus if gpu else usable_cores()
    sizes = dict.fromkeys([Size.of(recipe), Size.of(full)])    # the measured size, then the recipe's own
    lines = [(cost, project(cost, scenes, workers, cores, scenes_per_worker))
             for cost in (scene_cost(measurement, size) for size in sizes)]
    warnings = [w for cost, _ in lines for w in weak_growth(cost, measurement)]
    form = table.as_json if as_json else table.text
    shown = form(str(recipe_path), measurement, lines, gpu, scenes_per_worker, warnings)
    click.echo(json.dumps(shown, indent=1) if as_json else shown)
