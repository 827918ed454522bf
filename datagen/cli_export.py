"""`datagen export FORMAT DIR OUT`: scene directories -> layouts other training code reads."""
from __future__ import annotations

from pathlib import Path

import click


def _size(ctx, param, value):
    from .cli import _resolution

    return _resolution(ctx, param, value)


def _fractions(ctx, param, value):
    try:
        parts = tuple(float(v) for v in value.split(","))
        if len(parts) == 2:
            parts = (*parts, 0.0)
        if len(parts) != 3:
            raise ValueError
        return parts
    except ValueError:
        raise click.BadParameter(f"expected TRAIN,VAL[,TEST] fractions, got {value!r}") from None


@click.group()
def export() -> None:
    """Export a dataset for other people's training code (../shared/FORMATS.md)."""


@export.command("mvsnet")
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--size", callback=_size, default=None,
              help="WIDTHxHEIGHT: scale to cover and centre-crop, K adjusted (IterMVS 768x576, MVSFormer 2048x1536)")
@click.option("--layout", type=click.Choice(["blendedmvs", "eval"]), default="blendedmvs", show_default=True)
@click.option("--split", "split", callback=_fractions, default="0.95,0.05,0", show_default=True,
              help="train,val,test fractions of scenes")
@click.option("--split-seed", type=int, default=0, show_default=True)
@click.option("--no-mvsformer-links", is_flag=True, help="do not add the {scan}/{scan} -> . links MVSFormer needs")
def mvsnet(directory, out, size, layout, split, split_seed, no_mvsformer_links):
    """Multi-view scenes of DIRECTORY -> MVSNet / BlendedMVS layout in OUT (MVSFormer, IterMVS)."""
    from tqdm import tqdm

    from .exporters.mvsnet import ExportError, export_mvsnet

    try:
        summary = export_mvsnet(directory, out, size=size, layout=layout, split=split, split_seed=split_seed,
                                mvsformer_links=not no_mvsformer_links,
                                progress=lambda xs: tqdm(xs, unit="scene", desc="mvsnet"))
    except ExportError as e:
        raise click.ClickException(str(e)) from None
    for line in summary.skipped:
        click.echo(f"skipped {line}", err=True)
    counts = ", ".join(f"{k} {len(v)}" for k, v in summary.splits.items())
    click.echo(f"{len(summary.scans)} scan(s) exported to {out} ({layout}; {counts})")


@export.command("pointcloud")
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--stride", type=click.IntRange(min=1), default=1, show_default=True, help="keep every N-th pixel")
def pointcloud(directory, out, stride):
    """One labelled PLY per scene: visible points (depth) and object back surfaces (depth_back) in world frame."""
    from .exporters.pointcloud import export_pointclouds

    paths = export_pointclouds(directory, out, stride)
    if not paths:
        raise click.ClickException(f"{directory}: no complete scene directories")
    click.echo(f"{len(paths)} point cloud(s) in {out}")
