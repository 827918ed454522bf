"""`datagen export FORMAT DIR OUT`: scene directories -> layouts other training code reads."""
from __future__ import annotations

from pathlib import Path

import click

from datagen.cli.options import parse_fractions, parse_size
from datagen.exporters.base import ExportError
from datagen.exporters.bop import export_bop
from datagen.exporters.completion import export_completion
from datagen.exporters.crestereo import export_crestereo
from datagen.exporters.mono import export_mono
from datagen.exporters.mvsnet import export_mvsnet
from datagen.exporters.pointcloud import export_pointclouds
from datagen.exporters.sceneflow import export_sceneflow
from datagen.scene_dir.reader import SceneFileError


@click.group()
def export() -> None:
    """Export a dataset for other people's training code (docs/formats.md)."""


@export.command("mvsnet")
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.argument("out", type=click.Path(file_okay=False, path_type=Path))
@click.option("--size", callback=parse_size, default=None,
              help="WIDTHxHEIGHT: scale to cover and centre-crop, K adjusted (IterMVS 768x576, MVSFormer 2048x1536)")
@click.option("--layout", type=click.Choice(["blendedmvs", "eval"]), default="blendedmvs", show_default=True)
@click.option("--split", "split", callback=parse_fractions, default="0.95,0.05,0", show_default=True,
              help="train,val,test fractions of scenes")
@click.option("--split-seed", type=int, default=0, show_default=True)
@click.option("--no-mvsformer-links", is_flag=True, help="do not add the {scan}/{scan} -> . links MVSFormer needs")
def mvsnet(directory, out, size, layout, split, split_seed, no_mvsformer_links):
    """Multi-view scenes of DIRECTORY -> MVSNet / BlendedMVS layout in OUT (MVSFormer, IterMVS)."""
    from tqdm import tqdm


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
    try:
        paths = export_pointclouds(directory, out, stride)
    except SceneFileError as e:
        raise click.ClickException(str(e)) from None
    if not paths:
        raise click.ClickException(f"{directory}: no complete scene directories")
    click.echo(f"{len(paths)} point cloud(s) in {out}")


def _report(run, fmt: str, out: Path) -> None:
    """Run an exporter, turn its ExportError into a clean message and print a one-line summary (the exporter
    logs one warning line per skipped scene)."""
    try:
        summary = run()
    except ExportError as e:
        raise click.ClickException(str(e)) from None
    splits = ", ".join(f"{k} {len(v)}" for k, v in summary.splits.items() if v)
    counts = "".join(f"; {k} {v}" for k, v in summary.counts.items())
    click.echo(f"{len(summary.exported)} {fmt} sample(s) in {out} (scenes per split: {splits}{counts}; "
               f"{len(summary.skipped)} skipped)")


def _progress(name: str):
    from tqdm import tqdm

    return lambda xs: tqdm(xs, unit="scene", desc=name)


DIRECTORY = click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
OUT = click.argument("out", type=click.Path(file_okay=False, path_type=Path))
SPLIT_SEED = click.option("--split-seed", type=int, default=0, show_default=True)


def _split(default: str, what: str = "train,val,test fractions of scenes"):
    return click.option("--split", "split", callback=parse_fractions, default=default, show_default=True, help=what)


@export.command("sceneflow")
@DIRECTORY
@OUT
@click.option("--crops", is_flag=True, help="export each shelf crop as its own sequence instead of the full frames")
@click.option("--cleanpass", is_flag=True, help="also write frames_cleanpass/ from rgb_nobarrier.png")
@_split("0.9,0.1", "TRAIN,TEST fractions of scenes")
@SPLIT_SEED
def sceneflow(directory, out, crops, cleanpass, split, split_seed):
    """Stereo scenes -> SceneFlow FlyingThings3D layout (RAFT-Stereo root OUT, IGEV root OUT/FlyingThings3D)."""
    _report(lambda: export_sceneflow(directory, out, crops=crops, cleanpass=cleanpass, split=split,
                                     split_seed=split_seed, progress=_progress("sceneflow")), "sceneflow", out)


@export.command("crestereo")
@DIRECTORY
@OUT
@click.option("--crops", is_flag=True, help="export each shelf crop as its own sample instead of the full frames")
@click.option("--nobarrier", is_flag=True, help="images from rgb_nobarrier.png (barriers removed)")
@_split("0.95,0.05,0")
@SPLIT_SEED
def crestereo(directory, out, crops, nobarrier, split, split_seed):
    """Stereo scenes -> CREStereo's flat layout: *_left.jpg, *_right.jpg, *_left.disp.png, *_right.disp.png."""
    _report(lambda: export_crestereo(directory, out, crops=crops, nobarrier=nobarrier, split=split,
                                     split_seed=split_seed, progress=_progress("crestereo")), "crestereo", out)


@export.command("bop")
@DIRECTORY
@OUT
@click.option("--obj-ids", type=click.Path(exists=True, dir_okay=False, path_type=Path), default=None,
              help="obj_ids.json of an earlier export: keep its object ids")
@_split("1,0,0")
@SPLIT_SEED
def bop(directory, out, obj_ids, split, split_seed):
    """Scenes -> BOP 6D-pose format (items only, mm; depth_scale 0.1), models from the asset catalog."""
    _report(lambda: export_bop(directory, out, obj_ids=obj_ids, split=split, split_seed=split_seed,
                               progress=_progress("bop")), "bop", out)


@export.command("mono")
@DIRECTORY
@OUT
@click.option("--nobarrier", is_flag=True, help="rgb.png from rgb_nobarrier.png in scenes with barriers")
@_split("0.95,0.05,0")
@SPLIT_SEED
def mono(directory, out, nobarrier, split, split_seed):
    """Every view -> rgb.png, depth.npy (m), valid.png for monocular depth."""
    _report(lambda: export_mono(directory, out, nobarrier=nobarrier, split=split, split_seed=split_seed,
                                progress=_progress("mono")), "mono", out)


@export.command("completion")
@DIRECTORY
@OUT
@click.option("--density", type=click.FloatRange(0, 1, min_open=True), default=0.01, show_default=True,
              help="share of the valid pixels given as seeds")
@click.option("--pattern", type=click.Choice(["uniform", "lines"]), default="uniform", show_default=True,
              help="uniform random pixels, or sensor-like scan lines")
@click.option("--line-step", type=click.IntRange(min=1), default=None,
              help="rows between scan lines (--pattern lines; default round(1/sqrt(density)))")
@click.option("--seed", type=int, default=0, show_default=True)
@_split("0.95,0.05,0")
@SPLIT_SEED
def completion(directory, out, density, pattern, line_step, seed, split, split_seed):
    """Every view -> rgb.png, depth_gt.npy and sparse depth seeds (seeds.npy, sparse_depth.npy/.png)."""
    _report(lambda: export_completion(directory, out, density=density, pattern=pattern, line_step=line_step,
                                      seed=seed, split=split, split_seed=split_seed,
                                      progress=_progress("completion")), "completion", out)
