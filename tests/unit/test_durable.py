"""datagen.durable: fsync before every publishing rename and of the directory after it, one-step directory
replacement (and the backup fallback with its recovery), unique temp names, and clean-up that leaves a live
writer's temps alone. The publish paths that use it are tested in test_publish_crashes.py."""
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from datagen import durable

from crash_points import crash_states, leftovers, tree
from helpers import ROOT

DEAD_PID = 999999999   # above any pid_max: never a running process


@pytest.fixture
def journal(monkeypatch):
    """The fsyncs (by path) and renames the code makes, in order."""
    ops = []
    real_fsync, real_rename, real_replace = os.fsync, os.rename, os.replace

    def fsync(fd):
        ops.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
        return real_fsync(fd)

    def rename(a, b, _real=real_rename, _name="rename"):
        ops.append((_name, str(a), str(b)))
        return _real(a, b)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "rename", rename)
    monkeypatch.setattr(os, "replace", lambda a, b: rename(a, b, real_replace, "replace"))
    return ops


needs_proc = pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="reads fd paths from /proc")


@needs_proc
def test_a_file_is_fsynced_renamed_then_its_directory_fsynced(tmp_path, journal):
    tmp_path = tmp_path.resolve()   # /proc gives real paths
    target = tmp_path / "index.json"
    durable.write_text(target, "{}\n")
    (fsync_file, file_path), (replace, src, dst), (fsync_dir, dir_path) = journal
    assert (fsync_file, replace, fsync_dir) == ("fsync", "replace", "fsync")
    assert file_path == src and Path(src).name.startswith(".tmp-index.json-") and dst == str(target)
    assert dir_path == str(tmp_path)
    assert target.read_text() == "{}\n" and leftovers(tmp_path) == []


@needs_proc
def test_every_file_and_directory_of_a_tree_is_fsynced_before_the_rename_that_publishes_it(tmp_path, journal):
    tmp_path = tmp_path.resolve()
    tmp = tmp_path / ".tmp-000003-1-x"
    (tmp / "left" / "deep").mkdir(parents=True)
    for rel in ("scene.json", "left/rgb.png", "left/deep/depth.exr"):
        (tmp / rel).write_bytes(rel.encode())
    os.symlink(".", tmp / "loop")                      # not followed
    durable.publish_dir(tmp, tmp_path / "000003")
    at = next(i for i, op in enumerate(journal) if op[0] == "rename")
    before = {op[1] for op in journal[:at] if op[0] == "fsync"}
    assert before == {str(tmp / rel) for rel in ("scene.json", "left/rgb.png", "left/deep/depth.exr", "left",
                                                 "left/deep")} | {str(tmp)}
    assert journal[at][1:] == (str(tmp), str(tmp_path / "000003"))
    assert journal[at + 1:] == [("fsync", str(tmp_path))]


def test_publish_dir_never_overwrites_a_published_directory(tmp_path):
    (tmp_path / "final").mkdir()
    (tmp_path / "final" / "theirs").write_text("x")
    (tmp_path / "tmp").mkdir()
    with pytest.raises(OSError):
        durable.publish_dir(tmp_path / "tmp", tmp_path / "final")
    assert tree(tmp_path / "final") == {"theirs": b"x"}


def _folder(path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        (path / rel).parent.mkdir(parents=True, exist_ok=True)
        (path / rel).write_text(text)
    return path


OLD, NEW = {"asset.json": "old", "textures/part0.png": "old png"}, {"asset.json": "new", "render.npz": "new npz"}


def _as_bytes(files):
    return {k: v.encode() for k, v in files.items()}


@pytest.mark.parametrize("swap", [True, False], ids=["exchange", "backup"])
def test_replacing_a_directory_leaves_old_or_new_after_a_kill_at_any_step(tmp_path, monkeypatch, swap):
    """With the one-step swap the folder is always old or new; with the backup fallback it can be missing for a
    moment, with its old copy under the backup name, which recover() puts back."""
    if not swap:
        monkeypatch.setattr(durable, "_exchange", lambda a, b: False)
    disk = tmp_path / "lib"
    _folder(disk / "mug", OLD)

    def publish():
        durable.replace_dir(_folder(durable.temp_path(disk / "mug"), NEW), disk / "mug")

    states = crash_states(disk, publish, tmp_path / "states")
    seen = set()
    for s in states:
        now = tree(s.disk / "mug") if (s.disk / "mug").exists() else None
        if swap:
            assert now in (_as_bytes(OLD), _as_bytes(NEW)), s.label
        elif now is None:
            (backup,) = s.disk.glob(".old-mug-*")
            assert tree(backup) == _as_bytes(OLD), s.label
        durable.recover(s.disk)                      # what the next run does first
        after = tree(s.disk / "mug")
        assert after in (_as_bytes(OLD), _as_bytes(NEW)) and leftovers(s.disk) == [], s.label
        seen.add(after == _as_bytes(NEW))
    assert seen == {False, True} and states[-1].label == "finished"


def test_a_directory_replaces_a_link_or_a_file_too(tmp_path):
    (tmp_path / "target").mkdir()
    os.symlink("target", tmp_path / "scan")
    durable.replace_dir(_folder(tmp_path / "new", {"a": "1"}), tmp_path / "scan")
    assert not (tmp_path / "scan").is_symlink() and tree(tmp_path / "scan") == {"a": b"1"}
    (tmp_path / "file").write_text("x")
    durable.replace_dir(_folder(tmp_path / "new2", {"b": "2"}), tmp_path / "file")
    assert tree(tmp_path / "file") == {"b": b"2"} and (tmp_path / "target").is_dir()


def test_recover_restores_or_drops_dead_backups_and_keeps_live_ones(tmp_path):
    lost = _folder(tmp_path / f".old-lost-{DEAD_PID}-ab", {"a": "old"})       # replacement never landed
    _folder(tmp_path / "done", {"a": "new"})
    _folder(tmp_path / f".old-done-{DEAD_PID}-cd", {"a": "old"})             # it did
    _folder(tmp_path / f".tmp-half-{DEAD_PID}-ef", {"a": "half"})
    live_backup = _folder(tmp_path / f".old-busy-{os.getppid()}-01", {"a": "old"})   # a live writer's
    with durable.claimed_dir(tmp_path / f".tmp-mine-{DEAD_PID}-02"):         # locked: live whatever its pid
        assert durable.recover(tmp_path) == 3
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
            ["lost", "done", live_backup.name, f".tmp-mine-{DEAD_PID}-02"])
    assert tree(tmp_path / "lost") == {"a": b"old"} and tree(tmp_path / "done") == {"a": b"new"}
    assert not lost.exists()
    assert durable.recover(tmp_path) == 1            # the lock is free now
    assert durable.recover(tmp_path, "busy") == 0 and live_backup.exists()


def test_recover_by_name_touches_only_that_target(tmp_path):
    for name in ("out", "out-2"):
        _folder(tmp_path / f".tmp-{name}-{DEAD_PID}-ab", {"a": "x"})
    assert durable.recover(tmp_path, "out") == 1
    assert [p.name for p in tmp_path.iterdir()] == [f".tmp-out-2-{DEAD_PID}-ab"]


def test_temp_names_differ_between_calls_and_processes(tmp_path):
    here = {durable.temp_path(tmp_path / "k.npz").name for _ in range(100)}
    code = "import sys; from datagen import durable; print(durable.temp_path(sys.argv[1]).name)"
    there = subprocess.run([sys.executable, "-c", code, str(tmp_path / "k.npz")], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.strip()
    assert len(here) == 100 and there not in here
    assert all(n.startswith(".tmp-k.npz-") for n in here | {there})
    assert {n.split("-")[-2] for n in here} == {str(os.getpid())} and there.split("-")[-2] != str(os.getpid())


def test_two_concurrent_writers_of_one_file_do_not_share_a_temp(tmp_path):
    target, meet, names = tmp_path / "cache.npz", threading.Barrier(2), []

    def write(data):
        with durable.replacing(target) as f:
            names.append(Path(f.name).name)
            meet.wait(timeout=10)          # both temp files open at once
            f.write(data)

    threads = [threading.Thread(target=write, args=(bytes([k]) * 1000,)) for k in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(names)) == 2
    assert target.read_bytes() in (b"\1" * 1000, b"\2" * 1000) and leftovers(tmp_path) == []


def test_the_collision_cache_writes_under_a_unique_temp_name(tmp_path, monkeypatch):
    import coacd

    from datagen.assets import collision

    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64)
    monkeypatch.setattr(coacd, "run_coacd", lambda *a, **k: [(cube, None)])   # the cache is the subject, not CoACD
    names, real = [], durable.temp_path
    monkeypatch.setattr(durable, "temp_path", lambda target, *a: names.append(real(target, *a)) or names[-1])
    faces = np.array([[0, 1, 2]])
    for _ in range(2):
        for p in tmp_path.glob("*.npz"):
            p.unlink()
        collision.convex_hulls(cube, faces, "coacd", "fast", tmp_path)
    assert len(names) == 2 and names[0] != names[1] and all(f"-{os.getpid()}-" in n.name for n in names)
    assert len(list(tmp_path.glob("*.npz"))) == 1 and leftovers(tmp_path) == []


KILLED_AT_RENAME = """
import os, sys
from pathlib import Path
from datagen import durable
final = Path(sys.argv[1])
with durable.claimed_dir(durable.temp_path(final)) as tmp:     # as write_scene makes its temp dir
    (tmp / "left").mkdir()
    (tmp / "left" / "rgb.png").write_bytes(b"png")
    (tmp / "scene.json").write_text("{}")
    os.rename = lambda *a: os._exit(9)      # the kill: after the fsyncs, before the publishing rename
    durable.publish_dir(tmp, final)
"""


def test_a_writer_killed_before_its_rename_leaves_only_a_temp_the_next_run_removes(tmp_path):
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    child = subprocess.run([sys.executable, "-c", KILLED_AT_RENAME, str(scenes / "000001")], cwd=ROOT,
                           capture_output=True, text=True)
    assert child.returncode == 9, child.stderr
    (temp,) = scenes.iterdir()                                      # no half-published scene beside it
    assert temp.name.startswith(".tmp-000001-") and tree(temp) == {"left/rgb.png": b"png", "scene.json": b"{}"}
    assert durable.recover(scenes) == 1 and not any(scenes.iterdir())
