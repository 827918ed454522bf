"""The `datagen` command line: the group and its commands, one module per command group beside this one."""
from __future__ import annotations

import logging

import click

from datagen import __version__
from datagen.cli.assets import assets
from datagen.cli.check import preview, stats, verify
from datagen.cli.estimate import estimate
from datagen.cli.export import export
from datagen.cli.materials import materials
from datagen.cli.overlay import overlay
from datagen.cli.render import render, rerender
from datagen.cli.report import report
from datagen.cli.shard import shard


@click.group()
@click.version_option(__version__)
@click.option("-v", "--verbose", is_flag=True, help="debug logging")
def main(verbose: bool) -> None:
    """Synthetic, physically rendered training data for seeing through barriers and into transparent objects."""
    logging.basicConfig(level=logging.DEBUG if verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")


main.add_command(render)
main.add_command(rerender)
main.add_command(preview)
main.add_command(shard)
main.add_command(assets)
main.add_command(materials)
main.add_command(export)
main.add_command(verify)
main.add_command(stats)
main.add_command(report)
main.add_command(estimate)
main.add_command(overlay)
