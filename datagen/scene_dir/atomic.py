"""Atomic file writes: write beside the target under a temp name, then rename over it."""
from __future__ import annotations

import fcntl
import os
import uuid
from contextlib import contextmanager
from pathlib import Path

TMP_PREFIX = ".tmp-"


def atomic_write_text(path: Path, text: str) -> None:
    path = Path(path)
    tmp = path.with_name(f"{TMP_PREFIX}{path.name}.{uuid.uuid4().hex}")
    tmp.write_text(text)
    os.replace(tmp, path)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path = Path(path)
    tmp = path.with_name(f"{TMP_PREFIX}{path.name}.{uuid.uuid4().hex}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


@contextmanager
def claimed_dir(path: Path):
    """Make directory `path` and hold an exclusive flock on it while the block runs.

    The kernel drops the lock the moment the holder exits, however it dies (SIGKILL, out of memory), and before
    it turns into a zombie. So "is the lock free?" tells a dead writer's temp dir from a live one's where a pid
    cannot: a killed orphan lingers as a zombie with a live pid, and a pid means nothing on another host that
    shares the directory."""
    path = Path(path)
    path.mkdir()
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield path
    finally:
        os.close(fd)


def is_claimed(path: Path) -> bool:
    """True while a live process holds `path`'s `claimed_dir` lock."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)   # also releases the probe's own lock
    return False
