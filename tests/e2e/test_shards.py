"""WebDataset shards of a mixed dataset (shelf, tabletop, ToteMVS): read back by webdataset itself and by
datagen.shards.reader, deterministic, resumable, skipping corrupt scenes."""
import hashlib
import json
import logging
import shutil
import tarfile

import numpy as np
import pytest
import yaml

from datagen.recipe.models import parse_recipe
from datagen.run.local import run_local
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.shards.reader import read_scenes, read_shards
from datagen.shards.writer import ShardError, shard_dataset

from helpers import ROOT


def small(recipe: str, resolution):
    data = yaml.safe_load((ROOT / "scenes" / f"{recipe}.yaml").read_text())
    data["camera"]["resolution"] = list(resolution)
    data["render"]["spp"] = 4
    return parse_recipe(data, recipe)


@pytest.fixture(scope="module")
def mixed(backend, catalog, tmp_path_factory):
    """Three datasets, one scene each: shelf (stereo, bands, crops), tabletop (stereo, packaging), ToteMVS (six views)."""
    root = tmp_path_factory.mktemp("mixed")
    for recipe, resolution in (("shelf", (160, 128)), ("tabletop", (160, 128)), ("tote_mvs", (64, 64))):
        outcomes = run_local(small(recipe, resolution), catalog, 0, [0, 1] if recipe == "shelf" else [0],
                             root / recipe, {}, progress=False)
        assert all(o.ok for o in outcomes), [o.error for o in outcomes]
    return [root / "shelf", root / "tabletop", root / "tote_mvs"]


def digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.glob("*.tar"))}


@pytest.mark.parametrize("unit", ["scene", "view", "pair", "crop"])
def test_webdataset_reads_every_sample_with_its_arrays(mixed, tmp_path, unit):
    wds = pytest.importorskip("webdataset")
    summary = shard_dataset(mixed, tmp_path, unit=unit, per_shard=2, fractions=(1.0, 0.0, 0.0))
    index = json.loads((tmp_path / "index.json").read_text())
    urls = [str(tmp_path / name) for name in summary.shards]
    samples = list(wds.WebDataset(urls, shardshuffle=False).decode("rgb8"))
    assert sorted(s["__key__"] for s in samples) == sorted(index["samples"])
    assert len(samples) == sum(index["counts"].values()) > 0
    expected = {"scene": 4, "view": 2 * 2 + 2 + 6, "pair": 3}
    if unit in expected:
        assert len(samples) == expected[unit]
    for sample in samples:
        assert "." not in sample["__key__"]
        fields = set(index["samples"][sample["__key__"]]["members"])
        assert fields == {k for k in sample if not k.startswith("__")}
        depth_fields = [k for k in sample if k.endswith("depth.npy")]
        assert depth_fields
        for field in depth_fields:
            assert sample[field].dtype == np.float32 and sample[field].ndim == 2
    # one sample against its scene directory: same depth, same 8-bit pixels
    if unit == "pair":
        shelf = next(s for s in samples if s["__key__"].startswith("shelf_s000000"))
        scene = mixed[0] / "scenes" / "000000"
        assert np.array_equal(shelf["left.depth.npy"], read_exr(scene / "left" / "depth.exr")["Z"])
        assert np.array_equal(shelf["right.disparity.npy"], read_exr(scene / "right" / "disparity.exr")["D"])
        assert np.array_equal(shelf["left.rgb_nobarrier.png"], read_png(scene / "left" / "rgb_nobarrier.png")[..., :3])
        assert shelf["scene.json"]["scene_index"] == 0


def test_members_of_a_sample_are_adjacent_and_sorted(mixed, tmp_path):
    summary = shard_dataset(mixed, tmp_path, unit="view", per_shard=3, fractions=(1.0, 0.0, 0.0))
    for name in summary.shards:
        with tarfile.open(tmp_path / name) as tar:
            members = tar.getmembers()
        keys = [m.name.split(".", 1)[0] for m in members]
        runs = [k for i, k in enumerate(keys) if i == 0 or keys[i - 1] != k]
        assert len(runs) == len(set(runs)), "a sample's members are split across the tar"
        assert all(m.mtime == 0 and m.uname == "datagen" for m in members)


def test_shards_are_byte_identical_and_split_by_scene(mixed, tmp_path):
    a = shard_dataset(mixed, tmp_path / "a", unit="crop", max_bytes=200_000, fractions=(0.5, 0.5, 0.0), seed=3)
    shard_dataset(mixed, tmp_path / "b", unit="crop", max_bytes=200_000, fractions=(0.5, 0.5, 0.0), seed=3)
    assert digests(tmp_path / "a") == digests(tmp_path / "b") and len(a.shards) >= 2
    assert (tmp_path / "a" / "index.json").read_bytes() == (tmp_path / "b" / "index.json").read_bytes()
    index = json.loads((tmp_path / "a" / "index.json").read_text())
    split_of_scene = {}
    for key, entry in index["samples"].items():
        scene = key.rsplit("_c", 1)[0]
        split = index["shards"][entry["shard"]]["split"]
        assert split_of_scene.setdefault(scene, split) == split, "a scene's crops landed in two splits"
    for name, shard in index["shards"].items():
        assert hashlib.sha256((tmp_path / "a" / name).read_bytes()).hexdigest() == shard["sha256"]


def test_an_interrupted_run_leaves_no_half_shard_and_resumes(mixed, tmp_path, monkeypatch):
    import datagen.shards.writer as shards

    reference = tmp_path / "reference"
    shard_dataset(mixed, reference, unit="view", per_shard=2, fractions=(1.0, 0.0, 0.0))
    out = tmp_path / "out"
    real, written = shards.write_shard, []

    def dying(plan, folder):
        if len(written) == 2:               # the third shard dies half way: its temp file is all there is
            (folder / f".tmp-{plan.name}-999999999-deadbeef").write_bytes(b"half a tar")   # its writer is gone
            raise KeyboardInterrupt
        written.append(real(plan, folder))
        return written[-1]

    monkeypatch.setattr(shards, "write_shard", dying)
    with pytest.raises(KeyboardInterrupt):
        shard_dataset(mixed, out, unit="view", per_shard=2, fractions=(1.0, 0.0, 0.0))
    assert len(list(out.glob("*.tar"))) == 2 and not (out / "index.json").exists()
    monkeypatch.setattr(shards, "write_shard", real)
    summary = shard_dataset(mixed, out, unit="view", per_shard=2, fractions=(1.0, 0.0, 0.0))
    assert len(summary.kept) == 2 and not list(out.glob(".tmp-*"))
    assert digests(out) == digests(reference)
    with pytest.raises(ShardError, match="other scenes or options"):
        shard_dataset(mixed, out, unit="view", per_shard=3, fractions=(1.0, 0.0, 0.0))


def test_corrupt_and_partial_scenes_are_skipped_with_a_warning(mixed, tmp_path, caplog):
    copy = tmp_path / "shelfcopy"
    shutil.copytree(mixed[0], copy)
    (copy / "scenes" / "000001" / "left" / "depth.exr").write_bytes(b"not an exr")
    (copy / "scenes" / "000007").mkdir()                       # a partial scene: no scene.json
    with caplog.at_level(logging.WARNING, logger="datagen.shards"):
        summary = shard_dataset([copy], tmp_path / "out", unit="pair", per_shard=4, fractions=(1.0, 0.0, 0.0))
    assert summary.counts == {"train": 1}
    assert any("000001" in r.message for r in caplog.records) and any("000007" in r.message for r in caplog.records)


def test_datagen_io_reads_scene_directories_and_shards_alike(mixed, tmp_path):
    shard_dataset(mixed[:1], tmp_path, unit="view", per_shard=10, fractions=(1.0, 0.0, 0.0))
    from_shards = {s["__key__"]: s for s in read_shards(sorted(tmp_path.glob("*.tar")))}
    from_dirs = {s["__key__"]: s for s in read_scenes(mixed[0], unit="view")}
    assert from_shards.keys() == from_dirs.keys()
    for key, sample in from_dirs.items():
        assert set(sample) == set(from_shards[key])
        for field, value in sample.items():
            if isinstance(value, np.ndarray):
                assert np.array_equal(value, from_shards[key][field]), (key, field)
        assert sample["depth"].dtype == np.float32 and sample["instance"].dtype == np.uint16
