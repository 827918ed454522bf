"""Durable writes: whatever a rename publishes (a file, a directory tree) is on disk before the rename, the rename
is on disk after it, and every temp name says which process owns it (docs/scene-format.md, "Durability").

A rename is atomic but not durable by itself: after a power loss a renamed file can be empty unless its data was
fsynced first, and the rename can be undone unless its directory was fsynced after. So every publish here is
write -> flush -> fsync each file (and each directory of a tree) -> rename -> fsync the parent directory.

Temp and backup names are `{prefix}{target}-{pid}-{random}`, and a writer holds a lock on what it is writing, so
a later run removes only what a dead writer left (`recover`), never a live one's work. Imports nothing of datagen's:
every stage writes through it.
"""
from __future__ import annotations

import ctypes
import errno
import fcntl
import os
import shutil
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Iterator

TMP_PREFIX = ".tmp-"       # being written: never complete
BACKUP_PREFIX = ".old-"    # what replace_dir moved aside where it cannot swap; restored if the new one never landed

_AT_FDCWD = -100
_RENAME_EXCHANGE = 2       # linux/fs.h
_NO_EXCHANGE = (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP, errno.ENOTSUP)   # kernel or filesystem without it


def temp_path(target: Path, prefix: str = TMP_PREFIX) -> Path:
    """A name beside `target` that no other writer, here or on another host, uses."""
    target = Path(target)
    return target.with_name(f"{prefix}{target.name}-{os.getpid()}-{uuid.uuid4().hex[:12]}")


def _parse(name: str, prefix: str) -> tuple[str, int | None] | None:
    """(the target's name, the owner's pid or None) of a temp or backup name; None when it is not one."""
    if not name.startswith(prefix):
        return None
    body = name[len(prefix):]
    parts = body.rsplit("-", 2)
    if len(parts) == 3 and parts[1].isdigit():
        return parts[0], int(parts[1])
    return body, None


# ---- fsync -------------------------------------------------------------------------------------------------------

def fsync_path(path: Path) -> None:
    """Flush a file's data, or a directory's entries, to disk."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def fsync_tree(root: Path) -> None:
    """Every file and directory under `root`, then `root` itself. Links are not followed: a link is an entry of
    its directory, made durable with it."""
    for folder, _, files in os.walk(root, topdown=False):
        for name in files:
            path = os.path.join(folder, name)
            if not os.path.islink(path):
                fsync_path(path)
        fsync_path(folder)


# ---- files -------------------------------------------------------------------------------------------------------

@contextmanager
def replacing(path: Path, text: bool = False) -> Iterator[IO]:
    """A new file object whose content replaces `path` whole when the block ends without error: written under a
    temp name (locked while open), fsynced, renamed over `path`, then `path`'s directory fsynced."""
    path = Path(path)
    tmp = temp_path(path)
    try:
        with open(tmp, "x" if text else "xb") as f:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX)
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    fsync_path(path.parent)


def write_bytes(path: Path, data: bytes) -> None:
    with replacing(path) as f:
        f.write(data)


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode())


# ---- directories -------------------------------------------------------------------------------------------------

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


def publish_dir(tmp: Path, final: Path) -> None:
    """Rename the finished directory `tmp` to `final` once all of it is on disk. Raises OSError when `final`
    already exists and is not empty (another writer published it first)."""
    fsync_tree(tmp)
    os.rename(tmp, final)
    fsync_path(Path(final).parent)


def replace_dir(tmp: Path, final: Path) -> None:
    """Put the finished directory `tmp` at `final` once all of it is on disk, replacing what is there. Where the
    filesystem can (Linux renameat2 RENAME_EXCHANGE) one atomic swap: a reader sees the old or the new, never
    neither. Elsewhere the old one is renamed to a backup name first, which `recover` puts back if a crash came
    before the new one landed."""
    tmp, final = Path(tmp), Path(final)
    fsync_tree(tmp)
    if not os.path.lexists(final):
        os.rename(tmp, final)
        fsync_path(final.parent)
    elif _exchange(tmp, final):
        fsync_path(final.parent)
        _remove(tmp)            # the old one, now under the temp name; a crash here leaves a dead temp
    else:
        _replace_by_backup(tmp, final)


def _replace_by_backup(tmp: Path, final: Path) -> None:
    backup = temp_path(final, BACKUP_PREFIX)
    lock = os.open(final, os.O_RDONLY) if final.is_dir() and not final.is_symlink() else None
    try:
        if lock is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)   # the backup's owner is alive while this is held (recover)
        os.rename(final, backup)
        fsync_path(final.parent)
        try:
            os.rename(tmp, final)
        except OSError:
            if not os.path.lexists(final):
                os.rename(backup, final)
            raise
        fsync_path(final.parent)
    finally:
        if lock is not None:
            os.close(lock)
    _remove(backup)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths in one atomic step (Linux renameat2 RENAME_EXCHANGE); False where that is not available."""
    renameat2 = getattr(ctypes.CDLL(None, use_errno=True), "renameat2", None)
    if renameat2 is None:
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in _NO_EXCHANGE:
        return False
    raise OSError(err, os.strerror(err), str(a), None, str(b))


def _remove(path: Path) -> None:
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path, ignore_errors=True)
    else:
        try:
            os.unlink(path)
        except FileNotFoundError:
            pass


# ---- owners and recovery -----------------------------------------------------------------------------------------

def is_claimed(path: Path) -> bool:
    """True while a live process holds a lock on `path` (`claimed_dir`, `replacing`, replace_dir's backup)."""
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


def pid_running(pid: int) -> bool:
    """A live, not-yet-dead process on this host (a zombie has exited: its pid lingers until it is reaped)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True   # no /proc (not Linux): trust kill(0)


def owner_alive(path: Path, pid: int | None) -> bool:
    """A temp or backup is a live writer's while its lock is held, or while its pid (not this process's: this
    process knows its own temps are locked while in use) still runs here; the pid covers the moment between
    creating a temp and locking it."""
    return is_claimed(path) or (pid is not None and pid != os.getpid() and pid_running(pid))


def recover(folder: Path, name: str | None = None) -> int:
    """Clean up after dead writers in `folder` (only those of target `name` when given): a backup is put back
    where its replacement never landed and deleted where it did; a temp is deleted. A live writer's are left
    alone. Returns how many entries were restored or removed."""
    folder = Path(folder)
    if not folder.is_dir():
        return 0
    done = 0
    for prefix in (BACKUP_PREFIX, TMP_PREFIX):   # backups first: a swap's old copy may sit under a temp name
        for path in sorted(folder.glob(prefix + "*")):
            parsed = _parse(path.name, prefix)
            if parsed is None or (name is not None and parsed[0] != name) or owner_alive(path, parsed[1]):
                continue
            target = folder / parsed[0]
            try:
                if prefix == BACKUP_PREFIX and not os.path.lexists(target):
                    os.rename(path, target)
                    fsync_path(folder)
                else:
                    _remove(path)
            except OSError:          # another process recovered it first, or a read-only folder: leave it
                continue
            done += 1
    return done
