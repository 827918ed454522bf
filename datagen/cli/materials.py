"""`datagen materials ...`: list the material families and render swatch sheets of them."""
from __future__ import annotations

from pathlib import Path

import click

from datagen.cli.options import parse_variant, setup_backend
from datagen.recipe.families import family_names, load_family
from datagen.recipe.resources import MATERIALS_DIR
from datagen.render.swatches import write_sheet


@click.group()
def materials() -> None:
    """Material families (materials/*.yaml): list them, render swatches."""


@materials.command("list")
def list_families():
    """Every family with its class and variants."""
    for name in family_names():
        try:
            family = load_family(name)
        except ValueError as e:
            raise click.ClickException(str(e)) from None
        variants = ", ".join(f"{k} ({v.bsdf}, weight {v.weight:g})" for k, v in family.variants.items())
        click.echo(f"{name:14s} class {family.material_class:13s} {variants}")


@materials.command("sample")
@click.option("--family", "name", required=True, help="a family of materials/*.yaml")
@click.option("--variant", default=None, help="only this variant of the family")
@click.option("-n", "count", type=click.IntRange(1, 256), default=16, show_default=True)
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--size", type=click.IntRange(16, 1024), default=160, show_default=True, help="tile side in pixels")
@click.option("--spp", type=click.IntRange(min=1), default=64, show_default=True)
@click.option("--textureless", is_flag=True, help="as in textureless recipes: no texture or colour")
@click.option("--variant-backend", "backend_variant", callback=parse_variant, default=None,
              help="Mitsuba variant (default: best available)")
def sample(name, variant, count, out, seed, size, spp, textureless, backend_variant):
    """Render COUNT materials of a family on spheres into OUT/<family>.png, with their parameters in .json."""

    if name not in family_names():
        raise click.BadParameter(f"unknown material family {name!r}; families in {MATERIALS_DIR}: "
                                 f"{', '.join(family_names())}", param_hint="--family")
    try:
        family = load_family(name)
    except ValueError as e:     # the family's file is broken: the message names it and the key
        raise click.ClickException(str(e)) from None
    if variant is not None and variant not in family.variants:
        raise click.BadParameter(f"family {name!r} has no variant {variant!r}; variants: "
                                 f"{', '.join(sorted(family.variants))}", param_hint="--variant")
    setup_backend(backend_variant)
    png, record = write_sheet(family, count, out, seed=seed, size=size, spp=spp, variant=variant,
                              textureless=textureless)
    click.echo(f"{count} swatch(es) of {name} in {png} (parameters in {record.name})")
