"""`datagen report DIR`: what the runs that wrote DIR made, how fast, where the time went, and what failed."""
from __future__ import annotations

import json
from pathlib import Path

import click

from datagen.run.report import format_summary, read_runs, summarise


@click.command()
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="print the report as JSON")
def report(directory, as_json):
    """Sum up DIR/runs/*.jsonl: scenes done / failed / skipped, scenes per hour, mean and share of each stage,
    the largest worker's peak memory, and each failed scene with its reason."""
    if not read_runs(directory):
        raise click.ClickException(f"{directory}: no run logs (runs/*.jsonl)")
    summary = summarise(directory)
    click.echo(json.dumps(summary, indent=1) if as_json else format_summary(summary))
