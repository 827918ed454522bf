"""Options and parsers the command groups share: sizes, output folders or URLs, fractions, byte sizes, the asset
library and the HDRI library, and the Mitsuba backend."""
from __future__ import annotations

import os
from pathlib import Path

import click

from datagen.recipe.resources import HDRI_LIBRARY_ENV
from datagen.render import backend


def parse_resolution(ctx, param, value):
    if value is None:
        return None
    try:
        w, h = (int(v) for v in value.lower().split("x"))
        if w <= 0 or h <= 0:
            raise ValueError
        return w, h
    except ValueError:
        raise click.BadParameter(f"expected WIDTHxHEIGHT with positive integers, got {value!r}") from None


def parse_out(ctx, param, value):
    """A folder, or a URL that fsspec opens (s3://bucket/ds, file:///shared/ds): Path would fold its '//'."""
    if value is None or "://" in value:
        return value
    path = Path(value)
    if path.exists() and not path.is_dir():
        raise click.BadParameter(f"{value!r} is a file, not a folder")
    return path


def parse_variant(ctx, param, value):
    """--variant checked when the command line is read: a typo fails before the recipe's assets are built."""
    if value is not None:
        try:
            backend.check_variant(value)
        except ValueError as e:
            raise click.BadParameter(str(e)) from None
    return value


def setup_backend(variant: str | None):
    try:
        return backend.activate(variant)
    except ValueError as e:
        raise click.UsageError(str(e)) from None


def parse_bytes(ctx, param, value):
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




def parse_size(ctx, param, value):
    return parse_resolution(ctx, param, value)


def parse_fractions(ctx, param, value):
    try:
        parts = tuple(float(v) for v in value.split(","))
        if len(parts) == 2:
            parts = (*parts, 0.0)
        if len(parts) != 3:
            raise ValueError
    except ValueError:
        raise click.BadParameter(f"expected TRAIN,VAL[,TEST] fractions, got {value!r}") from None
    # checked here too (split_scans checks again), so a bad split fails before any scene is read
    if any(f < 0 for f in parts) or not 0.999 < sum(parts) < 1.001:
        raise click.BadParameter(f"fractions must be >= 0 and sum to 1, got {value!r}")
    return parts




LIBRARY_OPTION = click.option("--library", type=click.Path(file_okay=False, path_type=Path), default=None,
                              help="asset library folder (default: $DATAGEN_ASSET_LIBRARY or ~/.local/share/datagen/assets)")




def _hdri_library(ctx, param, value):
    """--hdri-library DIR: recipes' `library:` HDRIs come from DIR. Set as the environment variable, so that worker
    processes and Ray tasks (which inherit DATAGEN_* variables) resolve the same files."""
    if value is not None:
        os.environ[HDRI_LIBRARY_ENV] = str(Path(value).expanduser().resolve())
    return value


HDRI_LIBRARY_OPTION = click.option(
    "--hdri-library", type=click.Path(exists=True, file_okay=False, path_type=Path), callback=_hdri_library,
    expose_value=False, help=f"folder of .hdr/.exr files that recipes' library:* HDRIs draw from "
                             f"(default: ${HDRI_LIBRARY_ENV}, else the HDRIs bundled with datagen)")
