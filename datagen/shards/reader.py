"""Read datagen data back as plain numpy dicts: from scene directories or from WebDataset shards, with no torch
dependency (`torch_dataset` wraps either in a torch IterableDataset when torch is installed).

A sample is {"__key__": str, field: value}: fields are named as in the shards (`left.depth`, `scene`,
`crop`...): PNG -> uint8 / uint16 array, EXR and NPY -> float32 array, JSON -> dict."""
from __future__ import annotations

import io
import json
import tarfile
from pathlib import Path
from typing import Iterable, Iterator

import numpy as np
from PIL import Image

from datagen.scene_dir.imageio import read_exr
from datagen.shards.writer import iter_samples


def decode(field: str, data: bytes):
    """The value of one member by its extension (the last part of its field name)."""
    ext = field.rsplit(".", 1)[-1].lower()
    if ext == "png":
        return np.array(Image.open(io.BytesIO(data)))
    if ext == "npy":
        return np.load(io.BytesIO(data), allow_pickle=False)
    if ext == "json":
        return json.loads(data)
    if ext == "exr":
        return exr_array(data)
    return data


def exr_array(data: bytes) -> np.ndarray:
    """An EXR file's pixels: H x W for one channel, else H x W x C in X Y Z / R G B order."""
    import tempfile


    with tempfile.NamedTemporaryFile(suffix=".exr") as f:   # OpenEXR reads files, not buffers
        f.write(data)
        f.flush()
        channels = read_exr(Path(f.name))
    if len(channels) == 1:
        return next(iter(channels.values()))
    order = [c for c in ("X", "Y", "Z", "R", "G", "B") if c in channels] or sorted(channels)
    return np.stack([channels[c] for c in order], axis=-1)


def exr_handler(key: str, data: bytes):
    """A webdataset decoder handler for `.exr` members: `WebDataset(urls).decode("rgb8", exr_handler)`."""
    return exr_array(data) if key.lower().endswith("exr") else None


def _sample(key: str, members: dict[str, bytes]) -> dict:
    out = {"__key__": key}
    for field, data in members.items():
        name = field.rsplit(".", 1)[0]
        value = decode(field, data)
        if name in out and field.endswith(".exr"):   # the .npy copy of an EXR already gave this field
            continue
        out[name] = value
    return out


def read_shards(paths: Iterable[str | Path]) -> Iterator[dict]:
    """Samples of tar shards in order: adjacent members with the same key (up to the first dot) form one."""
    for path in paths:
        with tarfile.open(path) as tar:
            key, members = None, {}
            for info in tar:
                if not info.isfile() or info.name.startswith("__"):
                    continue
                base = info.name.rsplit("/", 1)[-1]
                k, _, field = base.partition(".")
                k = info.name[:len(info.name) - len(base)] + k
                if key is not None and k != key:
                    yield _sample(key, members)
                    members = {}
                key = k
                members[field] = tar.extractfile(info).read()
            if key is not None:
                yield _sample(key, members)


def read_scenes(root: str | Path, unit: str = "view", split_fractions=(1.0, 0.0, 0.0), seed: int = 0) -> Iterator[dict]:
    """Samples straight from scene directories, the same fields a shard of that unit would hold."""
    for sample in iter_samples(Path(root), unit, split_fractions, seed, with_exr=False):
        yield _sample(sample.key, sample.members)


def torch_dataset(source, **kw):
    """A torch IterableDataset over read_shards(paths) (a list of tar paths) or read_scenes(root) (a folder)."""
    import torch.utils.data

    class _Samples(torch.utils.data.IterableDataset):
        def __iter__(self):
            if isinstance(source, (str, Path)) and Path(source).is_dir():
                return read_scenes(source, **kw)
            return read_shards(source)

    return _Samples()
