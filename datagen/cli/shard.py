"""`datagen shard`: WebDataset tar shards of the complete scenes of one or more datasets."""
from __future__ import annotations

import time
from pathlib import Path

import click

from datagen.cli.options import parse_bytes, parse_fractions
from datagen.shards.writer import ShardError, shard_dataset


@click.command()
@click.argument("directories", nargs=-1, required=True, type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--samples-per-shard", type=click.IntRange(min=1), default=None, help="samples per shard")
@click.option("--max-shard-size", callback=parse_bytes, default=None, help="bytes per shard at most, e.g. 1GB (default)")
@click.option("--unit", type=click.Choice(["scene", "view", "pair", "crop"]), default="scene", show_default=True,
              help="one sample per scene, per view, per stereo pair, or per container crop")
@click.option("--split", "fractions", callback=parse_fractions, default="0.9,0.05,0.05", show_default=True,
              help="train,val,test fractions of scenes")
@click.option("--split-seed", type=int, default=0, show_default=True)
@click.option("--exr", is_flag=True, help="also store the EXR files (every float image is always stored as .npy)")
def shard(directories, out, samples_per_shard, max_shard_size, unit, fractions, split_seed, exr):
    """WebDataset tar shards OUT/{split}-{000000}.tar of the complete scenes of one or more datasets (keys then
    start with each dataset's folder name), plus OUT/index.json."""
    from tqdm import tqdm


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


