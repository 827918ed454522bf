"""Every publish path killed at every durability step (crash_points.py): a scene, an asset entry, an export, shards
and their index, an upload to a file:// URL. What a kill leaves is the old complete state or the new complete
state, never a partial one, and the next run cleans up and finishes. Also: the scene writer fsyncs every file
and the directory before its rename, an upload whose files are not all there with their sizes gets no
scene.json, and `datagen shard` leaves a live process's temp files alone."""
import json
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from datagen import durable
from datagen.scene_dir import destination
from datagen.scene_dir.writer import remove_stale_temps, scene_dir, write_scene
from datagen.spec.models import ToneSpec
from datagen.spec.sample import GroundTruth, Sample, ViewSample

from crash_points import crash_states, leftovers, tree
from helpers import ROOT

H, W = 6, 8


def fake_sample(index: int, shade: float = 0.5) -> Sample:
    """The smallest Sample write_scene takes: one 8x6 view (the writer reads only these fields)."""
    camera = SimpleNamespace(name="cam0", K=[[8.0, 0, 3.5], [0, 8.0, 2.5], [0, 0, 1]], world_to_camera=np.eye(4).tolist(),
                             width=W, height=H, fov_x_deg=53.0, stereo_pair=None)
    gt = GroundTruth(depth=np.full((H, W), 1.5, np.float32), instance=np.ones((H, W), np.uint16),
                     semantic=np.ones((H, W), np.uint16), material=np.ones((H, W), np.uint8),
                     normal=np.zeros((H, W, 3), np.float32))
    spec = SimpleNamespace(scene_index=index, classes={"semantic": {"0": "background", "1": "box"}, "material": {}},
                           code_version="test", render=SimpleNamespace(exposure=1.0, tone=ToneSpec(), linear_exr=False), crops=(),
                           to_json=lambda: json.dumps({"scene_index": index, "views": ["cam0"]}) + "\n")
    return Sample(spec, (ViewSample(camera, np.full((H, W, 3), shade, np.float32), gt),))


def scene_files(out: Path, index: int):
    folder = scene_dir(out, index)
    return tree(folder) if folder.exists() else None


# ---- scenes --------------------------------------------------------------------------------------------------

def test_a_scene_killed_at_any_step_is_complete_or_absent_and_the_next_run_finishes_it(tmp_path):
    reference = tmp_path / "reference"
    write_scene(reference, fake_sample(3))
    complete = scene_files(reference, 3)
    out = tmp_path / "out"
    out.mkdir()
    states = crash_states(out, lambda: write_scene(out, fake_sample(3)), tmp_path / "states")
    assert len(states) > len(complete)                      # a kill before each fsync, the rename, ...
    for s in states:
        assert scene_files(s.disk, 3) in (None, complete), s.label
        remove_stale_temps(s.disk)                           # what the next run does first
        write_scene(s.disk, fake_sample(3))
        assert scene_files(s.disk, 3) == complete and leftovers(s.disk) == [], s.label
        assert json.loads((s.disk / "classes.json").read_text())["semantic"]["1"] == "box"


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="reads fd paths from /proc")
def test_the_scene_writer_fsyncs_every_file_and_the_directory_before_its_rename(tmp_path, monkeypatch):
    out, ops = tmp_path.resolve() / "out", []
    real_fsync, real_rename = os.fsync, os.rename
    monkeypatch.setattr(os, "fsync", lambda fd: ops.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
                        or real_fsync(fd))
    monkeypatch.setattr(os, "rename", lambda a, b: ops.append(("rename", str(a), str(b))) or real_rename(a, b))
    final = write_scene(out, fake_sample(1))
    (at,) = [i for i, op in enumerate(ops) if op[0] == "rename" and op[2] == str(final)]
    tmp = Path(ops[at][1])
    synced = {Path(op[1]) for op in ops[:at] if op[0] == "fsync"}
    published = {tmp / p.relative_to(final) for p in final.rglob("*")} | {tmp}
    assert published <= synced and (final / "scene.json").is_file() and (final / "cam0" / "rgb.png").is_file()
    assert ops[at + 1] == ("fsync", str(final.parent))


# ---- asset entries -------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def two_imports(tmp_path_factory):
    """write_entry's arguments for one asset imported two ways (mm, then cm): the old entry and its replacement."""
    from datagen.assets import importer, storage
    from datagen.assets.entry import ImportOptions

    import asset_fixtures as fx

    src = tmp_path_factory.mktemp("src")
    calls = []
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(importer, "write_entry", lambda *args: calls.append(args) or storage.write_entry(*args))
        for units in ("auto", "cm"):
            importer.import_file(fx.broken_cube_obj(src), ImportOptions(units=units, collision="hull"),
                                 tmp_path_factory.mktemp("lib"))
    return calls


@pytest.mark.parametrize("swap", [True, False], ids=["exchange", "backup"])
def test_an_asset_entry_replaced_while_killed_is_the_old_or_the_new_one(tmp_path, monkeypatch, two_imports, swap):
    from datagen.assets import load_catalog
    from datagen.assets.storage import write_entry

    if not swap:
        monkeypatch.setattr(durable, "_exchange", lambda a, b: False)
    lib = tmp_path / "lib"
    (_, *old), (_, *new) = two_imports
    write_entry(lib / "broken_cube", *old)
    before = tree(lib / "broken_cube")
    states = crash_states(lib, lambda: write_entry(lib / "broken_cube", *new), tmp_path / "states")
    after = tree(lib / "broken_cube")
    assert before != after
    for s in states:
        entry = s.disk / "broken_cube"
        assert (tree(entry) in (before, after)) if entry.exists() else not swap, s.label
        catalog = load_catalog(s.disk, include_bundled=False)    # the next run: recovers, then lists the library
        assert tree(entry) in (before, after) and leftovers(s.disk) == [], s.label
        assert catalog.stored("broken_cube").entry.units == ("cm" if tree(entry) == after else "mm")


# ---- exports -------------------------------------------------------------------------------------------------

def _export(out: Path, version: str) -> None:
    from datagen.exporters.base import staged

    with staged(out) as tmp:
        (tmp / "train").mkdir()
        (tmp / "train" / "000000.png").write_text(f"image {version}")
        (tmp / "export.json").write_text(json.dumps({"version": version}))


@pytest.mark.parametrize("swap", [True, False], ids=["exchange", "backup"])
def test_an_export_replaced_while_killed_is_the_old_or_the_new_one(tmp_path, monkeypatch, swap):
    if not swap:
        monkeypatch.setattr(durable, "_exchange", lambda a, b: False)
    exports = tmp_path / "exports"
    _export(exports / "sf", "old")
    old = tree(exports / "sf")
    states = crash_states(exports, lambda: _export(exports / "sf", "new"), tmp_path / "states")
    new = tree(exports / "sf")
    for s in states:
        out = s.disk / "sf"
        assert (tree(out) in (old, new)) if out.exists() else not swap, s.label
        durable.recover(s.disk, "sf")                              # what staged() does first
        assert tree(out) in (old, new) and leftovers(s.disk) == [], s.label
        _export(out, "new")
        assert tree(out) == new and leftovers(s.disk) == [], s.label


# ---- shards and their index ----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("dataset")
    for index in range(3):
        write_scene(root, fake_sample(index, shade=0.2 + 0.3 * index))
    return root


def _shard(dataset, out):
    from datagen.shards.writer import shard_dataset

    return shard_dataset(dataset, out, unit="view", per_shard=1, fractions=(1.0, 0.0, 0.0))


def test_shards_killed_at_any_step_are_each_whole_and_the_next_run_finishes(dataset, tmp_path):
    reference = tmp_path / "reference"
    _shard(dataset, reference)
    complete = tree(reference)
    assert sorted(complete) == [".shard-run.json", "index.json", "train-000000.tar", "train-000001.tar",
                                "train-000002.tar"]
    out = tmp_path / "out"
    out.mkdir()
    for s in crash_states(out, lambda: _shard(dataset, out), tmp_path / "states"):
        now = {k: v for k, v in tree(s.disk).items() if not k.startswith(".tmp-")}
        assert all(v == complete[k] for k, v in now.items()), s.label     # every shard and the index whole
        assert "index.json" not in now or now == complete, s.label       # the index only once all shards are
        summary = _shard(dataset, s.disk)
        assert tree(s.disk) == complete and leftovers(s.disk) == [], s.label
        assert len(summary.kept) == sum(k.endswith(".tar") for k in now), s.label


HOLDER = """
import fcntl, os, sys, time
from pathlib import Path
out = Path(sys.argv[1])
locked = out / f".tmp-train-000000.tar-{os.getpid()}-a1"          # as durable.replacing names and locks it
f = open(locked, "xb")
fcntl.flock(f.fileno(), fcntl.LOCK_EX)
(out / f".tmp-train-000001.tar-{os.getpid()}-b2").write_bytes(b"")  # created, not yet locked: its pid runs
print("held", flush=True)
time.sleep(60)
"""


def test_datagen_shard_leaves_a_live_processs_temp_files_alone(dataset, tmp_path):
    from click.testing import CliRunner

    from datagen.cli.shard import shard   # the `datagen shard` command (the whole CLI would load Mitsuba)

    out = tmp_path / "out"
    out.mkdir()
    dead = out / ".tmp-train-000002.tar-999999999-c3"
    dead.write_bytes(b"half a tar")
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(out)], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        done = CliRunner().invoke(shard, [str(dataset), str(out), "--samples-per-shard", "1", "--split", "1,0,0",
                                         "--unit", "view"])
        assert done.exit_code == 0, done.output
        assert sorted(p.name for p in out.glob(".tmp-*")) == [f".tmp-train-000000.tar-{holder.pid}-a1",
                                                               f".tmp-train-000001.tar-{holder.pid}-b2"]
    finally:
        holder.kill()
        holder.wait()
    assert len(list(out.glob("*.tar"))) == 3
    _shard(dataset, out)                     # the holder is gone now: its temps are stale
    assert leftovers(out) == []


# ---- uploads -------------------------------------------------------------------------------------------------

def test_an_upload_to_a_file_url_killed_at_any_step_has_scene_json_only_beside_every_file(tmp_path):
    stage = tmp_path / "stage"
    write_scene(stage, fake_sample(4))
    complete = scene_files(stage, 4)
    dest = tmp_path / "dest"
    dest.mkdir()
    url = f"file://{dest}"
    for s in crash_states(dest, lambda: destination.publish_scene(stage, url, 4), tmp_path / "states"):
        now = {k: v for k, v in (scene_files(s.disk, 4) or {}).items() if not Path(k).name.startswith(".tmp-")}
        assert "scene.json" not in now or now == complete, s.label
        destination.publish_scene(stage, f"file://{s.disk}", 4)   # the next run redoes a scene without scene.json
        assert scene_files(s.disk, 4) == complete and leftovers(s.disk) == [], s.label
    assert destination.complete_indices(url) == {4}


@pytest.mark.parametrize("kind", ["file", "memory"])
def test_an_upload_with_a_short_file_gets_no_scene_json(tmp_path, monkeypatch, kind):
    import fsspec

    stage = tmp_path / "stage"
    write_scene(stage, fake_sample(5))
    url = f"file://{tmp_path / 'dest'}" if kind == "file" else f"memory://durability-{os.getpid()}-{tmp_path.name}"
    fs_class = type(fsspec.core.url_to_fs(url)[0])
    real = fs_class.put_file

    def short(self, lpath, rpath, *args, **kwargs):   # a transfer that stopped early without an error
        real(self, lpath, rpath, *args, **kwargs)
        if rpath.endswith("rgb.png"):
            self.pipe_file(rpath, Path(lpath).read_bytes()[:10])

    monkeypatch.setattr(fs_class, "put_file", short)
    with pytest.raises(OSError, match=r"upload incomplete.*rgb.png \(10 bytes"):
        destination.publish_scene(stage, url, 5)
    assert destination.complete_indices(url) == set()
    monkeypatch.setattr(fs_class, "put_file", real)
    destination.publish_scene(stage, url, 5)
    assert destination.complete_indices(url) == {5}
