"""`datagen assets ...`: import scans into the asset library, list the catalog, check the library."""
from __future__ import annotations

import logging
import sys
from pathlib import Path

import click

from datagen.assets import AssetError, library_dir, load_catalog
from datagen.assets.check import check_entry, check_library
from datagen.assets.entry import ImportOptions
from datagen.assets.importer import import_file, material_hint
from datagen.assets.manifest import read_manifest
from datagen.assets.meshread import MESH_SUFFIXES
from datagen.assets.storage import read_entry
from datagen.cli.options import LIBRARY_OPTION
from datagen.recipe.validation import first_error

log = logging.getLogger("datagen.assets")

def _mesh_files(paths: tuple[Path, ...]) -> list[Path]:
    """Files as given; folders searched for mesh files, leaving out existing collision meshes."""
    files = []
    for p in paths:
        if p.is_dir():
            for f in sorted(p.rglob("*")):
                if f.suffix.lower() not in MESH_SUFFIXES:
                    continue
                if "collision" in f.stem.lower() or "vhacd" in f.stem.lower():
                    log.info("%s: looks like a collision mesh; skipped (import it by name to include it)", f)
                    continue
                files.append(f)
        else:
            files.append(p)
    return files


def _failure(path: Path, error: Exception) -> str:
    """One line naming the file once: AssetError messages start with it already; a manifest row's bad option
    (ValidationError) is named by its key."""
    from pydantic import ValidationError

    if isinstance(error, ValidationError):
        return f"{path}: {first_error(error, ImportOptions)}"
    message = str(error)
    return message if message.startswith(str(path)) else f"{path}: {message}"


@click.group()
def assets() -> None:
    """Import meshes into the asset library and inspect the catalog."""


@assets.command("import")
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--manifest", type=click.Path(exists=True, dir_okay=False, path_type=Path), default=None,
              help="TSV/CSV table of files with id, category, license, units columns")
@click.option("--id", "asset_id", default=None, help="asset id (one file only; default: from the file name)")
@click.option("--category", default=None, help="category (semantic class); default: the asset id")
@click.option("--units", type=click.Choice(["auto", "m", "cm", "mm"]), default="auto", show_default=True)
@click.option("--up", type=click.Choice(["z", "y"]), default="z", show_default=True)
@click.option("--license", "license_", default="unknown", show_default=True)
@click.option("--material-class", type=click.Choice(["auto", "diffuse", "specular", "transparent", "soft_plastic",
                                                     "hard_plastic"]), default="auto", show_default=True)
@click.option("--tag", "tags", multiple=True, help="tag for recipe pools (tag:NAME); repeatable")
@click.option("--triangle-budget", type=click.IntRange(min=100), default=10000, show_default=True)
@click.option("--texture-cap", type=click.IntRange(min=16), default=2048, show_default=True,
              help="longest texture side kept (px)")
@click.option("--collision", type=click.Choice(["coacd", "hull"]), default="coacd", show_default=True)
@click.option("--collision-quality", type=click.Choice(["fast", "default", "fine"]), default="default", show_default=True)
@click.option("--density", type=click.FloatRange(min=0, min_open=True), default=None, help="kg/m^3 (default: by category)")
@LIBRARY_OPTION
def import_(paths, manifest, asset_id, category, units, up, license_, material_class, tags, triangle_budget,
            texture_cap, collision, collision_quality, density, library):
    """Import mesh files (OBJ, PLY, STL, GLB/glTF, OFF) or folders of them into the asset library."""
    from pydantic import ValidationError


    base = dict(category=category, units=units, up=up, license=license_, material_class=material_class,
                tags=tuple(tags), triangle_budget=triangle_budget, texture_cap=texture_cap, collision=collision,
                collision_quality=collision_quality, density=density)
    jobs = [(f, asset_id, {}, "") for f in _mesh_files(paths)]
    try:
        if manifest is not None:
            jobs += [(r.path, r.asset_id, r.fields, r.description) for r in read_manifest(manifest)]
    except AssetError as e:
        raise click.ClickException(str(e)) from None
    if not jobs:
        raise click.UsageError("nothing to import: give mesh files, folders or --manifest")
    if asset_id and len(jobs) > 1:
        raise click.UsageError("--id names one asset: give exactly one file")
    lib = library_dir(library)
    failed = 0
    for path, aid, fields, desc in jobs:
        try:
            opts = {**base, **fields}
            hint = material_hint(desc)
            if opts["material_class"] == "auto" and hint:
                opts["material_class"] = hint
            result = import_file(path, ImportOptions(**opts), lib, asset_id=aid)
        except (AssetError, ValidationError, OSError) as e:
            failed += 1
            click.echo(f"FAILED {_failure(path, e)}", err=True)
            continue
        e = result.entry
        click.echo(f"{result.status:9s} {e.asset_id:28s} {result.seconds:6.1f} s  {e.triangles_source:7d} -> "
                   f"{e.triangles_render:6d} tris  {e.collision_hulls:2d} hulls  {e.mass.mass:6.3f} kg"
                   + (f"  flags: {'; '.join(e.flags)}" if e.flags else ""))
    click.echo(f"{len(jobs) - failed} of {len(jobs)} imported into {lib}" + (f"; {failed} failed" if failed else ""))
    if failed:
        sys.exit(1)


@assets.command("list")
@LIBRARY_OPTION
def list_(library):
    """Every asset recipes can draw from: bundled defaults, primitives and the library."""

    try:
        catalog = load_catalog(library)
    except AssetError as e:
        raise click.ClickException(str(e)) from None
    click.echo(f"{'id':28s} {'category':16s} {'origin':9s} {'size (cm)':20s} {'tris':>6s} {'hulls':>5s} {'kg':>6s}  tags")
    for asset_id, item in sorted(catalog.entries.items()):
        size, tris, hulls, kg = "(recipe)", "", "", ""
        if item.folder is not None:
            if (item.folder / "asset.json").is_file():
                e = read_entry(item.folder)
                size = "x".join(f"{100 * d:.1f}" for d in e.dimensions)
                tris, hulls, kg = str(e.triangles_render), str(e.collision_hulls), f"{e.mass.mass:.3f}"
            else:
                size = "(built on first use)"
        click.echo(f"{asset_id:28s} {item.category:16s} {item.origin:9s} {size:20s} {tris:>6s} {hulls:>5s} {kg:>6s}  "
                   f"{','.join(item.tags)}")
    click.echo(f"{len(catalog.entries)} assets; library: {catalog.library}")


@assets.command("check")
@LIBRARY_OPTION
@click.option("--bundled/--no-bundled", default=False, help="also build and check the bundled defaults")
def check(library, bundled):
    """Re-validate every library entry; exit status 1 if any has a problem."""

    lib = library_dir(library)
    results = check_library(lib)
    if bundled:
        try:
            catalog = load_catalog(library)
        except AssetError as e:
            raise click.ClickException(str(e)) from None
        for asset_id, item in catalog.entries.items():
            if item.origin == "bundled":
                try:
                    item.materialise()
                    results[f"bundled:{asset_id}"] = check_entry(item.folder)
                except AssetError as e:
                    results[f"bundled:{asset_id}"] = [str(e)]
    bad = {k: v for k, v in results.items() if v}
    for name, problems in sorted(results.items()):
        click.echo(f"{'ok     ' if not problems else 'PROBLEM'} {name}")
        for problem in problems:
            click.echo(f"        {problem}")
    click.echo(f"{len(results)} entries checked in {lib}: {len(bad)} with problems")
    if bad:
        sys.exit(1)
