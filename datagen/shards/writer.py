"""Scene directories -> WebDataset tar shards (docs/formats.md, WebDataset), deterministic and resumable.

A sample is one unit (a scene, a view, a stereo pair or a container crop) with every file that belongs to it;
its key has no dots, its members are adjacent and sorted (webdataset's TarWriter), float EXRs also go in as
`.npy` (webdataset has no EXR decoder). Shards are written under a temp name, fsynced and renamed when complete;
OUT/index.json (sample -> shard, member sizes, sha256 per shard, counts per split) is written last, the same way.
The same input and options give byte-identical shards, so a killed run started again keeps the finished shards
and writes the rest; it removes only temp files whose writer is gone, never a live run's."""
from __future__ import annotations

import hashlib
import io
import json
import logging
import tarfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Iterator

import numpy as np

from datagen import durable
from datagen.exporters.base import split_scans
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_exr
from datagen.scene_dir.reader import SceneFileError, complete_scenes, scene_json

log = logging.getLogger("datagen.shards")

UNITS = ("scene", "view", "pair", "crop")
MTIME = 0                   # fixed member time and owner: the same input gives byte-identical shards
OWNER = "datagen"


class ShardError(ValueError):
    """Options or an output folder that cannot be used."""


@dataclass(frozen=True)
class ShardSample:
    key: str                        # no dots (webdataset cuts the key at the first dot)
    split: str
    members: dict[str, bytes]       # field (e.g. "left.depth.npy") -> bytes

    @property
    def size(self) -> int:
        return sum(len(v) for v in self.members.values())


def _npy(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def view_members(vdir: Path, with_exr: bool) -> dict[str, bytes]:
    """A view folder's files as shard members: PNG and JSON as they are, every EXR as .npy (H x W, or H x W x 3
    for normals: channel order X Y Z / R G B) and, with with_exr, also as the EXR itself."""
    members = {}
    for path in sorted(vdir.iterdir()):
        stem, suffix = path.stem, path.suffix.lower()
        if "." in stem or not path.is_file():
            continue
        if suffix in (".png", ".json"):
            members[f"{stem}{suffix}"] = path.read_bytes()
        elif suffix == ".exr":
            channels = read_exr(path)
            names = [c for c in ("X", "Y", "Z") if c in channels] if len(channels) == 3 and "X" in channels else \
                [c for c in ("R", "G", "B") if c in channels] if len(channels) == 3 else sorted(channels)
            array = channels[names[0]] if len(names) == 1 else np.stack([channels[c] for c in names], axis=-1)
            members[f"{stem}.npy"] = _npy(array.astype(np.float32))
            if with_exr:
                members[f"{stem}.exr"] = path.read_bytes()
    return members


def _prefixed(prefix: str, members: dict[str, bytes]) -> dict[str, bytes]:
    return {f"{prefix}.{k}": v for k, v in members.items()}


def dataset_name(root: Path) -> str:
    """A dataset folder's name as a key prefix: letters, digits, '-' and '_' only (no dots in keys)."""
    name = "".join(c if c.isalnum() or c in "-_" else "-" for c in Path(root).resolve().name)
    return name or "dataset"


def scene_samples(scene: Path, unit: str, split: str, with_exr: bool, prefix: str = "") -> list[ShardSample]:
    """The samples of one scene directory for a unit; stereo units of a scene without a pair give none."""
    spec = scene_json(scene)
    name = f"{prefix}s{scene.name}"
    meta = {"scene.json": (scene / schema.SCENE_JSON).read_bytes()}
    views = list(spec["views"])
    pair = next((json.loads((scene / v / schema.CAMERA_JSON).read_text()).get("stereo_pair") for v in views[:1]), None)
    if unit == "scene":
        members = dict(meta)
        for v in views:
            members.update(_prefixed(v, view_members(scene / v, with_exr)))
        return [ShardSample(name, split, members)]
    if unit == "view":
        return [ShardSample(f"{name}_{v}", split, {**meta, **view_members(scene / v, with_exr)}) for v in views]
    if unit == "pair":
        if not pair:
            return []
        members = dict(meta)
        for v in pair:
            members.update(_prefixed(v, view_members(scene / v, with_exr)))
        return [ShardSample(f"{name}_{pair[0]}_{pair[1]}", split, members)]
    samples = []
    for crop in spec.get("crops", []):
        cdir = scene / schema.CROPS / f"c{crop['container_id']:03d}"
        members = {**meta, "crop.json": (cdir / schema.CROP_JSON).read_bytes()}
        for v in sorted(p.name for p in cdir.iterdir() if p.is_dir()):
            members.update(_prefixed(v, view_members(cdir / v, with_exr)))
        samples.append(ShardSample(f"{name}_c{crop['container_id']:03d}", split, members))
    return samples


def iter_samples(roots, unit: str, fractions, seed: int, with_exr: bool) -> Iterator[ShardSample]:
    """Every sample of the complete scenes under each root (keys prefixed with the root's folder name when there
    are several), scene by scene in index order, split by scene within each root; a scene that cannot be read
    is skipped with a warning."""
    roots = [Path(roots)] if isinstance(roots, (str, Path)) else [Path(r) for r in roots]
    for root in roots:
        scenes = complete_scenes(root)
        base = root / schema.SCENES if (root / schema.SCENES).is_dir() else root
        for partial in sorted(p for p in base.glob("*") if p.is_dir() and p not in scenes):
            log.warning("skipping %s: not a complete scene directory (no scene.json)", partial)
        split_of = {name: split for split, names in split_scans([s.name for s in scenes], fractions, seed).items()
                    for name in names}
        prefix = f"{dataset_name(root)}_" if len(roots) > 1 else ""
        for scene in scenes:
            try:
                samples = scene_samples(scene, unit, split_of[scene.name], with_exr, prefix)
            except Exception as e:   # noqa: BLE001 - a corrupt scene never stops the others
                log.warning("skipping %s: %s: %s", scene, type(e).__name__, e)
                continue
            yield from samples


@dataclass
class ShardPlan:
    split: str
    number: int
    samples: list[ShardSample] = field(default_factory=list)

    @property
    def name(self) -> str:
        return f"{self.split}-{self.number:06d}.tar"


def plan_shards(samples: Iterable[ShardSample], per_shard: int | None, max_bytes: int | None) -> Iterator[ShardPlan]:
    """Group samples into shards per split, in order: a shard closes at per_shard samples, or before a sample
    would take it past max_bytes (a single larger sample gets a shard of its own)."""
    open_shards: dict[str, ShardPlan] = {}
    counts: dict[str, int] = {}
    for sample in samples:
        shard = open_shards.get(sample.split)
        full = shard is not None and (
            (per_shard is not None and len(shard.samples) >= per_shard)
            or (max_bytes is not None and shard.samples and sum(s.size for s in shard.samples) + sample.size > max_bytes))
        if shard is None or full:
            if shard is not None:
                yield shard
            number = counts.get(sample.split, 0)
            counts[sample.split] = number + 1
            shard = open_shards[sample.split] = ShardPlan(sample.split, number)
        shard.samples.append(sample)
    yield from (s for s in open_shards.values() if s.samples)


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def write_shard(plan: ShardPlan, out: Path) -> Path:
    """One tar via webdataset's TarWriter (sorted members, fixed mtime and owner), renamed into place."""
    import webdataset as wds

    final = out / plan.name
    with durable.replacing(final) as f:
        writer = wds.TarWriter(f, user=OWNER, group=OWNER, mode=0o644, encoder=False, mtime=MTIME,
                               format=tarfile.USTAR_FORMAT)
        for sample in plan.samples:
            writer.write({"__key__": sample.key, **sample.members})
        writer.close()
    return final


RUN_FILE = ".shard-run.json"


def _claim(out: Path, roots: list[Path], options: dict) -> None:
    """Record what OUT's shards are made of (the scenes' scene.json hashes and the options); a run into an OUT
    made of anything else is refused, so finished shards found there can be kept as they are."""
    scenes = {f"{dataset_name(r)}/{p.name}": hashlib.sha256((p / schema.SCENE_JSON).read_bytes()).hexdigest()
              for r in roots for p in complete_scenes(r)}
    claim = json.dumps({"options": options, "scenes": scenes}, sort_keys=True)
    path = out / RUN_FILE
    if path.is_file() and path.read_text() != claim:
        raise ShardError(f"{out} holds shards of other scenes or options ({path}); shard into an empty folder")
    if not path.is_file():
        if any(out.glob("*.tar")):
            raise ShardError(f"{out} holds shards this tool did not record; shard into an empty folder")
        durable.write_text(path, claim)


def _unreadable(scenes: list[Path]) -> list[str]:
    """`NAME: reason` for each scene whose scene.json cannot be read (checked before any shard is written)."""
    problems = []
    for scene in scenes:
        try:
            scene_json(scene)
        except SceneFileError as e:
            problems.append(f"{scene.name}: {e}")
    return problems


@dataclass
class ShardSummary:
    shards: list[str]
    written: list[str]
    kept: list[str]
    counts: dict[str, int]
    bytes: int


def shard_dataset(roots, out: Path, *, unit: str = "scene", per_shard: int | None = None,
                  max_bytes: int | None = None, fractions=(0.9, 0.05, 0.05), seed: int = 0, with_exr: bool = False,
                  progress: Callable | None = None) -> ShardSummary:
    if unit not in UNITS:
        raise ShardError(f"--unit: expected one of {', '.join(UNITS)}, got {unit!r}")
    if (per_shard is None) == (max_bytes is None):
        raise ShardError("give exactly one of --samples-per-shard and --max-shard-size")
    if (per_shard is not None and per_shard < 1) or (max_bytes is not None and max_bytes < 1):
        raise ShardError("shard limits must be positive")
    roots = [Path(roots)] if isinstance(roots, (str, Path)) else [Path(r) for r in roots]
    for root in roots:
        scenes = complete_scenes(root)
        if not scenes:
            raise ShardError(f"{root}: no complete scene directories")
        unreadable = _unreadable(scenes)
        if len(unreadable) == len(scenes):     # else those are skipped with a warning, as any corrupt scene
            raise ShardError(f"{root}: no scene can be sharded: " + "; ".join(unreadable))
    names = [dataset_name(r) for r in roots]
    if len(set(names)) != len(names):
        raise ShardError(f"datasets need distinct folder names (their keys' prefixes), got {names}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    durable.recover(out)   # temp files a killed run left (never a finished shard); a live run's are locked
    options = {"unit": unit, "samples_per_shard": per_shard, "max_shard_bytes": max_bytes, "split": list(fractions),
               "split_seed": seed, "exr": with_exr}
    _claim(out, roots, options)
    index = {"unit": unit, "options": options, "samples": {}, "shards": {}, "counts": {}}
    plans = plan_shards(iter_samples(roots, unit, fractions, seed, with_exr), per_shard, max_bytes)
    written, kept = [], []
    for plan in progress(plans) if progress else plans:
        path = out / plan.name
        if path.is_file():      # finished by an earlier run of the same input and options (_claim): same bytes
            kept.append(plan.name)
        else:
            write_shard(plan, out)
            written.append(plan.name)
        index["shards"][plan.name] = {"sha256": _sha256(path), "bytes": path.stat().st_size,
                                      "samples": len(plan.samples), "split": plan.split}
        for sample in plan.samples:
            index["samples"][sample.key] = {"shard": plan.name, "members": {k: len(v) for k, v in sample.members.items()}}
            index["counts"][plan.split] = index["counts"].get(plan.split, 0) + 1
    durable.write_text(out / "index.json", json.dumps(index, indent=1, sort_keys=True) + "\n")
    return ShardSummary(sorted(index["shards"]), written, kept, index["counts"],
                        sum(s["bytes"] for s in index["shards"].values()))
