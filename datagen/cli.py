"""The `datagen` command line."""
from __future__ import annotations

import logging
import sys
import time
from pathlib import Path

import click

from datagen import __version__
from datagen.cli_assets import LIBRARY_OPTION, assets
from datagen.cli_check import stats, verify
from datagen.cli_export import export
from datagen.cli_materials import materials
from datagen.cli_report import report


def _resolution(ctx, param, value):
    if value is None:
        return None
    try:
        w, h = (int(v) for v in value.lower().split("x"))
        if w <= 0 or h <= 0:
            raise ValueError
        return w, h
    except ValueError:
        raise click.BadParameter(f"expected WIDTHxHEIGHT with positive integers, got {value!r}") from None


def _out_path_or_url(ctx, param, value):
    """A folder, or a URL that fsspec opens (s3://bucket/ds, file:///shared/ds): Path would fold its '//'."""
    if value is None or "://" in value:
        return value
    path = Path(value)
    if path.exists() and not path.is_dir():
        raise click.BadParameter(f"{value!r} is a file, not a folder")
    return path


def _setup_backend(variant: str | None):
    from datagen.render import backend

    try:
        return backend.activate(variant)
    except ValueError as e:
        raise click.UsageError(str(e)) from None


@click.group()
@click.version_option(__version__)
@click.option("-v", "--verbose", is_flag=True, help="debug logging")
def main(verbose: bool) -> None:
    """Synthetic, physically rendered training data for seeing through barriers and into transparent objects."""
    logging.basicConfig(level=logging.DEBUG if verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")


@main.command()
@click.option("--recipe", "recipe_path", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--scenes", type=click.IntRange(min=1), required=True, help="number of scenes (indices 0..N-1)")
@click.option("--out", callback=_out_path_or_url, required=True,
              help="output folder, or a URL fsspec opens (s3://..., gs://..., file://...)")
@click.option("--spp", type=click.IntRange(min=1), default=None, help="samples per pixel (overrides the recipe)")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="dataset seed")
@click.option("--resolution", callback=_resolution, default=None, help="WIDTHxHEIGHT (overrides the recipe)")
@click.option("--variant", default=None, help="Mitsuba variant (default: cuda, else llvm, else scalar spectral)")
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
def render(recipe_path, scenes, out, spp, seed, resolution, variant, workers, scenes_per_worker, shard_text,
           executor, ray_address, cpus_per_task, max_retries, no_progress, library):
    """Generate scenes 0..SCENES-1 of RECIPE (or one shard of them) into OUT/scenes/; complete scenes are skipped
    (resume). OUT/runs/*.jsonl logs every scene; `datagen report OUT` sums them up."""
    from datagen.assets import AssetError, load_catalog
    from datagen.executor_ray import RayOptions, ray_available
    from datagen.executors import DatasetMismatch, default_workers, parse_shard, run_local, shard_indices
    from datagen.layouts.scene import check_recipe
    from datagen.recipe.models import RecipeError, load_recipe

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
    try:
        recipe = load_recipe(recipe_path).with_overrides(spp=spp, resolution=resolution)
        check_recipe(recipe, str(recipe_path))
        catalog = load_catalog(library)
        # build bundled assets and read every stored one now: a bad asset fails before any rendering
        catalog.prepare(catalog.resolve_pool(recipe.objects.pool, where=f"{recipe_path}: objects.pool"))
    except (RecipeError, AssetError) as e:
        raise click.ClickException(str(e)) from None
    backend = _setup_backend(variant)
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


@main.command()
@click.argument("scene_json", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True)
@click.option("--variant", default=None, help="Mitsuba variant")
@LIBRARY_OPTION
def rerender(scene_json, out, variant, library):
    """Re-render one scene exactly from its scene.json into OUT/scenes/."""
    from pydantic import ValidationError

    from datagen.assets import AssetError, load_catalog
    from datagen.pipeline import render_spec
    from datagen.recipe.validation import format_errors
    from datagen.scene_dir.writer import write_scene
    from datagen.spec.models import SceneSpec

    try:
        spec = SceneSpec.from_json(scene_json.read_text())
    except ValidationError as e:
        raise click.ClickException(format_errors(scene_json, e, SceneSpec)) from None
    try:
        catalog = load_catalog(library)
        for k, obj in enumerate(spec.objects):
            if obj.primitive is None and obj.role != "packaging":
                catalog.item(obj.asset_id, where=f"{scene_json}: objects[{k}].asset_id")
                catalog.stored(obj.asset_id)
    except AssetError as e:
        raise click.ClickException(str(e)) from None
    _setup_backend(variant)
    try:
        written = write_scene(out, render_spec(spec, catalog))
    except ValueError as e:   # e.g. --out holds another dataset's classes.json
        raise click.ClickException(str(e)) from None
    click.echo(f"scene {spec.scene_index} " + (f"written to {written}" if written else f"already complete in {out}"))


@main.command()
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
def preview(directory):
    """Write a contact sheet per scene to DIR/previews/{index}.png (RGB, depth, instance, material)."""
    from datagen.checks.preview import write_previews

    paths = write_previews(directory)
    click.echo(f"{len(paths)} preview(s) in {directory / 'previews'}")


def _bytes(ctx, param, value):
    if value is None:
        return None
    units = {"KB": 10**3, "MB": 10**6, "GB": 10**9, "TB": 10**12, "B": 1}
    text = value.strip().upper()
    for unit, factor in units.items():
        if text.endswith(unit):
            try:
                return int(float(text[: -len(unit)]) * factor)
            except ValueError:
                break
    raise click.BadParameter(f"expected a size such as 500MB or 1GB, got {value!r}")


@main.command()
@click.argument("directories", nargs=-1, required=True, type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--samples-per-shard", type=click.IntRange(min=1), default=None, help="samples per shard")
@click.option("--max-shard-size", callback=_bytes, default=None, help="bytes per shard at most, e.g. 1GB (default)")
@click.option("--unit", type=click.Choice(["scene", "view", "pair", "crop"]), default="scene", show_default=True,
              help="one sample per scene, per view, per stereo pair, or per container crop")
@click.option("--split", "split", default="0.9,0.05,0.05", show_default=True, help="train,val,test fractions of scenes")
@click.option("--split-seed", type=int, default=0, show_default=True)
@click.option("--exr", is_flag=True, help="also store the EXR files (every float image is always stored as .npy)")
def shard(directories, out, samples_per_shard, max_shard_size, unit, split, split_seed, exr):
    """WebDataset tar shards OUT/{split}-{000000}.tar of the complete scenes of one or more datasets (keys then
    start with each dataset's folder name), plus OUT/index.json."""
    from tqdm import tqdm

    from datagen.cli_export import _fractions
    from datagen.shards.writer import ShardError, shard_dataset

    fractions = _fractions(None, None, split)
    if samples_per_shard is None and max_shard_size is None:
        max_shard_size = 10**9
    started = time.perf_counter()
    try:
        summary = shard_dataset(directories, out, unit=unit, per_shard=samples_per_shard, max_bytes=max_shard_size,
                                fractions=fractions, seed=split_seed, with_exr=exr,
                                progress=lambda xs: tqdm(xs, unit="shard", desc="shards"))
    except ShardError as e:
        raise click.ClickException(str(e)) from None
    seconds = time.perf_counter() - started
    counts = ", ".join(f"{k} {v}" for k, v in sorted(summary.counts.items()))
    click.echo(f"{len(summary.shards)} shard(s) in {out} ({counts} samples; {len(summary.written)} written, "
               f"{len(summary.kept)} kept from an earlier run), {summary.bytes / 1e6:.1f} MB in {seconds:.1f} s")


main.add_command(assets)
main.add_command(materials)
main.add_command(export)
main.add_command(verify)
main.add_command(stats)
main.add_command(report)

if __name__ == "__main__":
    main()
