"""`datagen render` and `datagen rerender`: scenes of a recipe (or one scene.json) into OUT/scenes/."""
from __future__ import annotations

import sys
import time
from pathlib import Path

import click

from datagen.assets import AssetError, load_catalog
from datagen.cli.options import (HDRI_LIBRARY_OPTION, LIBRARY_OPTION, parse_out, parse_resolution, parse_variant,
                                 setup_backend)
from datagen.layouts.scene import check_recipe
from datagen.recipe.models import RecipeError, load_recipe
from datagen.recipe.resources import DEFAULT_RECIPE, ROOT, describe, resolve
from datagen.recipe.validation import format_errors
from datagen.run.local import DatasetMismatch, default_workers, parse_shard, run_local, shard_indices
from datagen.run.pipeline import render_spec
from datagen.run.ray_executor import RayOptions, ray_available
from datagen.scene_dir.writer import write_scene
from datagen.spec.models import SceneSpec


def _shown(path: Path) -> str:
    """A path relative to the working directory when it lies below it (shorter in messages)."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


@click.command()
@click.option("--recipe", "recipe_path", default=None, type=click.Path(dir_okay=False, path_type=Path),
              help=f"recipe YAML (default: {DEFAULT_RECIPE.relative_to(ROOT)} of the datagen checkout)")
@click.option("--scenes", type=click.IntRange(min=1), required=True, help="number of scenes (indices 0..N-1)")
@click.option("--out", callback=parse_out, default=None,
              help="output folder, or a URL fsspec opens (s3://..., gs://..., file://...) "
                   "(default: out/<recipe name> in the working directory)")
@click.option("--spp", type=click.IntRange(min=1), default=None, help="samples per pixel (overrides the recipe)")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="dataset seed")
@click.option("--resolution", callback=parse_resolution, default=None, help="WIDTHxHEIGHT (overrides the recipe)")
@click.option("--variant", callback=parse_variant, default=None,
              help="Mitsuba variant (default: cuda, else llvm, else scalar spectral)")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="worker processes (default: the usable cores on CPU variants, 1 on a GPU)")
@click.option("--scenes-per-worker", type=click.IntRange(min=1), default=50, show_default=True,
              help="scenes a worker process renders before it is replaced by a fresh one")
@click.option("--shard", "shard_text", default=None, metavar="k/K",
              help="render only the scenes i with i % K == k (run K of these, anywhere, into one OUT)")
@click.option("--executor", type=click.Choice(["local", "ray"]), default="local", show_default=True,
              help="local: worker processes on this machine; ray: one Ray task per scene on a Ray cluster")
@click.option("--ray-address", default=None, metavar="auto|HOST:PORT",
              help="the Ray cluster to join (default: start Ray on this machine for the run)")
@click.option("--cpus-per-task", type=click.IntRange(min=1), default=1, show_default=True,
              help="ray: CPUs each scene task reserves (its renderer threads)")
@click.option("--max-retries", type=click.IntRange(min=0), default=3, show_default=True,
              help="ray: re-runs of a scene task whose worker process or node died")
@click.option("--no-progress", is_flag=True, help="no progress bar")
@LIBRARY_OPTION
@HDRI_LIBRARY_OPTION
def render(recipe_path, scenes, out, spp, seed, resolution, variant, workers, scenes_per_worker, shard_text,
           executor, ray_address, cpus_per_task, max_retries, no_progress, library):
    """Generate scenes 0..SCENES-1 of RECIPE (or one shard of them) into OUT/scenes/; complete scenes are skipped
    (resume). OUT/runs/*.jsonl logs every scene; `datagen report OUT` sums them up."""

    if executor == "ray" and not ray_available():
        raise click.UsageError("--executor ray needs Ray: pip install 'datagen[ray]'")
    if executor == "local" and ray_address is not None:
        raise click.UsageError("--ray-address needs --executor ray")
    if executor == "ray" and workers is not None:
        raise click.UsageError("--workers is for --executor local; Ray runs as many tasks as the cluster has CPUs "
                               "(see --cpus-per-task)")
    ray = RayOptions(ray_address, cpus_per_task, max_retries) if executor == "ray" else None
    try:
        shard = parse_shard(shard_text) if shard_text is not None else None
    except ValueError as e:
        raise click.BadParameter(str(e), param_hint="--shard") from None
    chosen = recipe_path is None or out is None
    recipe_path = DEFAULT_RECIPE if recipe_path is None else recipe_path
    try:
        recipe = load_recipe(recipe_path).with_overrides(spp=spp, resolution=resolution)
        check_recipe(recipe, str(recipe_path))
        out = Path("out") / recipe.name if out is None else out
        if chosen:
            click.echo(f"rendering {scenes} scene(s) of {_shown(recipe_path)} into {out}/")
        catalog = load_catalog(library)
        # build bundled assets and read every stored one now: a bad asset fails before any rendering
        catalog.prepare(catalog.resolve_pool(recipe.objects.pool, where=f"{recipe_path}: objects.pool"))
    except (RecipeError, AssetError) as e:
        raise click.ClickException(str(e)) from None
    backend = setup_backend(variant)
    indices = shard_indices(scenes, shard)
    header = {"recipe": str(recipe_path), "recipe_hash": recipe.digest(), "seed": seed, "variant": backend.variant,
              "shard": shard_text, **({"ray_address": ray_address} if ray else {})}
    started = time.perf_counter()
    try:
        outcomes = run_local(recipe, catalog, seed, indices, out, header, progress=not no_progress,
                             workers=workers or default_workers(backend.variant), scenes_per_worker=scenes_per_worker,
                             variant=backend.variant, ray=ray, in_process=False)
    except DatasetMismatch as e:
        raise click.ClickException(str(e)) from None
    failed = [o for o in outcomes if not o.ok]
    written = [o for o in outcomes if o.ok and not o.skipped]
    elapsed = time.perf_counter() - started
    click.echo(f"{len(written)} scene(s) written to {out}/scenes, {len(failed)} failed, "
               f"{len(indices) - len(written) - len(failed)} already complete, in {elapsed / 60:.1f} min "
               f"({elapsed / max(len(written), 1):.0f} s per scene written)")
    if failed:
        click.echo(f"failed scenes {[o.index for o in failed]}: see {out}/runs", err=True)
        sys.exit(1)


@click.command()
@click.argument("scene_json", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True)
@click.option("--variant", callback=parse_variant, default=None, help="Mitsuba variant")
@LIBRARY_OPTION
@HDRI_LIBRARY_OPTION
def rerender(scene_json, out, variant, library):
    """Re-render one scene exactly from its scene.json into OUT/scenes/."""
    from pydantic import ValidationError


    try:
        spec = SceneSpec.from_json(scene_json.read_text())
    except ValidationError as e:
        raise click.ClickException(format_errors(scene_json, e, SceneSpec)) from None
    if spec.overlay is not None:
        raise click.ClickException(f"{scene_json}: overlay: bands over a photo ({spec.overlay.photos[0]}), not a "
                                   "rendered scene; run datagen overlay on the photo with the same --seed")
    env = spec.lights.environment
    if env.type == "hdri" and not resolve(env.path).is_file():
        raise click.ClickException(f"{scene_json}: lights.environment.path: no HDRI at {describe(env.path)}")
    try:
        catalog = load_catalog(library)
        for k, obj in enumerate(spec.objects):
            if obj.primitive is None and obj.role != "packaging":
                catalog.item(obj.asset_id, where=f"{scene_json}: objects[{k}].asset_id")
                catalog.stored(obj.asset_id)
    except AssetError as e:
        raise click.ClickException(str(e)) from None
    setup_backend(variant)
    try:
        written = write_scene(out, render_spec(spec, catalog))
    except ValueError as e:   # e.g. --out holds another dataset's classes.json
        raise click.ClickException(str(e)) from None
    click.echo(f"scene {spec.scene_index} " + (f"written to {written}" if written else f"already complete in {out}"))


