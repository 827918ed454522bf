"""Simulated kills for the durability tests (import it as `crash_points`; tests/ is on the path).

A publish is run once to count its durability steps (os.rename, os.replace, os.fsync, os.unlink, shutil.rmtree and
durable's atomic swap), then once per step k from the same starting state: just before step k would run, the
folder is copied (what a kill at that moment leaves on disk: no cleanup handler runs on a kill) and the run is
stopped there. The copies' temp names carry this process's pid with no lock held, which durable.recover treats
as a dead writer's, as the next run after a real kill sees them."""
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from datagen import durable

STEPS = ((os, "rename"), (os, "replace"), (os, "fsync"), (os, "unlink"), (shutil, "rmtree"), (durable, "_exchange"))


class Crash(BaseException):
    """Stands for the kill: a BaseException, so no `except Exception` in the code under test swallows it."""


@dataclass(frozen=True)
class CrashState:
    step: int
    label: str     # the step the kill came before, e.g. "rename(.tmp-000003-..., 000003)"; "finished" after the last
    disk: Path     # a copy of the folder as the kill left it


def _label(name: str, args) -> str:
    shown = [Path(a).name if isinstance(a, (str, os.PathLike)) else _fd_name(a) if isinstance(a, int) else "?"
             for a in args[:2]]
    return f"{name}({', '.join(shown)})"


def _fd_name(fd: int) -> str:
    try:
        return Path(os.readlink(f"/proc/self/fd/{fd}")).name
    except OSError:
        return f"fd {fd}"


def _run(publish, crash_at: int, root: Path, disk: Path) -> tuple[int, str]:
    """publish() with every step counted; at step `crash_at` root is copied to `disk` and Crash raised (steps
    after that, in the code's own cleanup, run for real but are not counted: the copy is what a kill leaves)."""
    count, crashed, label = [0], [False], ["finished"]
    with pytest.MonkeyPatch.context() as mp:
        for owner, name in STEPS:
            def step(*args, _real=getattr(owner, name), _name=name, **kwargs):
                if not crashed[0]:
                    if count[0] == crash_at:
                        crashed[0], label[0] = True, _label(_name, args)
                        shutil.copytree(root, disk, symlinks=True)
                        raise Crash
                    count[0] += 1
                return _real(*args, **kwargs)
            mp.setattr(owner, name, step)
        try:
            publish()
        except Crash:
            pass
    return count[0], label[0]


def crash_states(root: Path, publish, scratch: Path) -> list[CrashState]:
    """One state per step of publish() (a kill just before it), then the finished state; publish() starts from
    root's current contents every time, and root is left as the finished run leaves it."""
    root, scratch = Path(root), Path(scratch)
    pristine = scratch / "pristine"
    shutil.copytree(root, pristine, symlinks=True)

    def restore():
        shutil.rmtree(root)
        shutil.copytree(pristine, root, symlinks=True)

    steps, _ = _run(publish, -1, root, scratch / "unused")
    assert steps > 0, "publish() took no durability step"
    states = []
    for k in range(steps):
        restore()
        _, label = _run(publish, k, root, scratch / f"kill-{k:03d}")
        states.append(CrashState(k, label, scratch / f"kill-{k:03d}"))
    restore()
    publish()
    shutil.copytree(root, scratch / "finished", symlinks=True)
    states.append(CrashState(steps, "finished", scratch / "finished"))
    return states


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under `folder` by relative path (a link as its target), for comparing whole states."""
    folder = Path(folder)
    out = {}
    for path in sorted(folder.rglob("*")):
        rel = path.relative_to(folder).as_posix()
        if path.is_symlink():
            out[rel] = b"-> " + os.fsencode(os.readlink(path))
        elif path.is_file():
            out[rel] = path.read_bytes()
    return out


def leftovers(folder: Path) -> list[str]:
    """Temp and backup entries anywhere under `folder`."""
    return sorted(p.relative_to(folder).as_posix() for p in Path(folder).rglob("*")
                  if p.name.startswith((durable.TMP_PREFIX, durable.BACKUP_PREFIX)))
