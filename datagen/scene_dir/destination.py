"""Where a run's scenes go when OUT is a URL (s3://, gs://, file://, ... anything fsspec opens) instead of a path.

A scene is made exactly as for a path, into a local staging folder, then uploaded: every file but scene.json
first, then a listing that checks each of them is there with its size, scene.json last. An object store has no
rename, so scene.json's presence is what "complete" means there, as it is on disk (writer.py); a run killed
mid-upload leaves a prefix without scene.json, which the next run overwrites. An object store writes an object
whole or not at all; a local filesystem (file://) does not, so there every file is fsynced and scene.json and
the other single files are written under a temp name and renamed (datagen.durable). classes.json is written
when the run starts, README.md with the first scene. The run log is written locally and uploaded every
RUNLOG_SYNC_SECONDS and at the end, so a killed run keeps all but its last minute.
fsspec (and the filesystem's own package, such as s3fs or gcsfs) is needed only for URL outputs.
"""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from datagen import durable
from datagen.scene_dir import schema

SCENE_FILE = schema.SCENE_JSON
RUNLOG_SYNC_SECONDS = 60.0


def is_url(out) -> bool:
    return isinstance(out, str) and "://" in out


def _fs(url: str):
    try:
        import fsspec
    except ImportError:
        raise RuntimeError(f"{url}: writing to a URL needs fsspec: pip install 'datagen[ray]'") from None
    fs, root = fsspec.core.url_to_fs(url)
    return fs, root.rstrip("/")


def complete_indices(url: str) -> set[int]:
    """Indices of the scenes under URL/scenes/ that have their scene.json."""
    fs, root = _fs(url)
    found = fs.glob(f"{root}/scenes/[0-9][0-9][0-9][0-9][0-9][0-9]/{SCENE_FILE}")
    return {int(Path(p).parent.name) for p in found}


def first_scene_json(url: str) -> tuple[str, dict] | None:
    """(its URL, its content) for the lowest complete scene, or None."""
    done = sorted(complete_indices(url))
    if not done:
        return None
    fs, root = _fs(url)
    path = f"{root}/scenes/{done[0]:06d}/{SCENE_FILE}"
    return path, json.loads(fs.cat_file(path))


def read_text(url: str, name: str) -> str | None:
    fs, root = _fs(url)
    try:
        return fs.cat_file(f"{root}/{name}").decode()
    except FileNotFoundError:
        return None


def publish_scene(stage: Path, url: str, index: int) -> None:
    """Upload staged OUT files for scene `index`: its directory (scene.json last, once every other file is
    verified there with its size), then the dataset README if URL does not have it yet (the run wrote
    classes.json before any scene)."""
    fs, root = _fs(url)
    scene = Path(stage) / schema.SCENES / schema.scene_name(index)
    prefix = f"{root}/scenes/{index:06d}"
    files = {f"{prefix}/{p.relative_to(scene).as_posix()}": p for p in sorted(scene.rglob("*")) if p.is_file()}
    spec = files.pop(f"{prefix}/{SCENE_FILE}")
    if _is_local(fs):   # a killed upload's temp scene.json or README.md
        durable.recover(Path(prefix))
        durable.recover(Path(root))
    for target, path in files.items():
        fs.makedirs(target.rsplit("/", 1)[0], exist_ok=True)
        fs.put_file(str(path), target)
    _verify_uploaded(fs, prefix, {target: path.stat().st_size for target, path in files.items()})
    if _is_local(fs):
        durable.fsync_tree(prefix)
    _put_bytes(fs, f"{prefix}/{SCENE_FILE}", spec.read_bytes())
    readme = Path(stage) / "README.md"
    if readme.is_file() and not fs.exists(f"{root}/README.md"):
        _put_bytes(fs, f"{root}/README.md", readme.read_bytes())


def _verify_uploaded(fs, prefix: str, sizes: dict[str, int]) -> None:
    """Raise unless every target is listed under `prefix` with its size (one listing, not a request per file)."""
    fs.invalidate_cache(prefix)   # a listing cached before the uploads would not show them
    found = {name: info.get("size") for name, info in fs.find(prefix, detail=True).items()}
    wrong = [f"{t} ({'missing' if t not in found else f'{found[t]} bytes, expected {n}'})"
             for t, n in sizes.items() if found.get(t) != n]
    if wrong:
        raise OSError(f"upload incomplete, scene.json not written: {', '.join(wrong[:5])}"
                      + (f" and {len(wrong) - 5} more" if len(wrong) > 5 else ""))


def _is_local(fs) -> bool:
    protocols = (fs.protocol,) if isinstance(fs.protocol, str) else tuple(fs.protocol)
    return "file" in protocols


def _put_bytes(fs, target: str, data: bytes) -> None:
    """One file whole: an object store's PUT is; on a local filesystem, a durable write and rename."""
    if _is_local(fs):
        Path(target).parent.mkdir(parents=True, exist_ok=True)
        durable.write_bytes(Path(target), data)
    else:
        fs.makedirs(target.rsplit("/", 1)[0], exist_ok=True)
        fs.pipe_file(target, data)


def put_text(url: str, name: str, text: str) -> None:
    fs, root = _fs(url)
    _put_bytes(fs, f"{root}/{name}", text.encode())


def staging_dir() -> tempfile.TemporaryDirectory:
    """A local folder a scene is made in before it is uploaded."""
    return tempfile.TemporaryDirectory(prefix="datagen-stage-")


class SyncedFile:
    """A local copy of URL/name, uploaded whole at most every RUNLOG_SYNC_SECONDS (object stores cannot append)."""

    def __init__(self, url: str, name: str, local: Path):
        self.url, self.name, self.local, self._last = url, name, Path(local), 0.0

    def sync(self, force: bool = False) -> None:
        if force or time.monotonic() - self._last >= RUNLOG_SYNC_SECONDS:
            put_text(self.url, self.name, self.local.read_text())
            self._last = time.monotonic()
