"""Where the repository's data files live (datagen runs from a checkout: `make setup` installs it editable), and
the path forms a recipe may use for files it did not ship beside itself:

- `pybullet_data:REL`   a file in the pybullet wheel's own data folder (`pybullet_data:kiva_shelf/model.sdf`);
- `bundled:PATTERN`     datagen's bundled HDRIs (assets/hdri; `bundled:*` is all of them);
- `library:PATTERN`     the user's HDRI library (`--hdri-library DIR` or $DATAGEN_HDRI_LIBRARY); with none set,
                        the bundled HDRIs, so shipped recipes (`library:*`) run on a fresh clone.

Any other text is a plain path, relative to the working directory. A form is kept as written in recipes and
scene.json, so neither depends on where the checkout or the library lives; `resolve` turns it into a file.
"""
from __future__ import annotations

import fnmatch
import os
from functools import lru_cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
MATERIALS_DIR = ROOT / "materials"      # material families (*.yaml), illuminant and camera spectra
SCENES_DIR = ROOT / "scenes"            # the shipped recipes
DEFAULT_RECIPE = SCENES_DIR / "tote.yaml"
BUNDLED_HDRI_DIR = ROOT / "assets" / "hdri"
HDRI_LIBRARY_ENV = "DATAGEN_HDRI_LIBRARY"
HDRI_SUFFIXES = (".hdr", ".exr")


class ResourceError(ValueError):
    """A file a recipe or scene names is not there; drawing the scene again cannot help."""


@lru_cache(maxsize=None)
def read_yaml(path: Path) -> object:
    """A bundled YAML file, parsed once per process (they are read-only data)."""
    return yaml.safe_load(Path(path).read_text())


def hdri_library() -> Path | None:
    """The user's HDRI library ($DATAGEN_HDRI_LIBRARY, which `--hdri-library` sets), or None."""
    value = os.environ.get(HDRI_LIBRARY_ENV)
    return Path(value).expanduser() if value else None


def _pybullet_data() -> Path:
    import pybullet_data  # a path module: no physics engine starts

    return Path(pybullet_data.getDataPath())


def _form(text: str) -> tuple[str, str]:
    """(form, rest) for `form:rest` texts of a known form, else ("", text)."""
    form, sep, rest = text.partition(":")
    return (form, rest) if sep and form in ("pybullet_data", "bundled", "library") else ("", text)


def _root(form: str) -> Path:
    if form == "pybullet_data":
        return _pybullet_data()
    if form == "library" and hdri_library() is not None:
        return hdri_library()
    return BUNDLED_HDRI_DIR


def resolve(text: str) -> Path:
    """The file (or folder) a recipe path names; it may not exist (callers say what they expected)."""
    form, rest = _form(str(text))
    return _root(form) / rest if form else Path(rest)


def describe(text: str) -> str:
    """Where a path form looked, for error messages: `library:*` -> '... in the HDRI library /x (...)'."""
    form, rest = _form(str(text))
    if form == "library":
        where = (f"the HDRI library {hdri_library()} (${HDRI_LIBRARY_ENV})" if hdri_library() is not None
                 else f"the bundled HDRIs {BUNDLED_HDRI_DIR} (no ${HDRI_LIBRARY_ENV} / --hdri-library set)")
        return f"{str(text)!r} (files matching {rest!r} in {where})"
    return f"{str(text)!r} ({resolve(text).resolve()})"


def hdri_files(text: str) -> list[str]:
    """The HDRIs an environment path names, in name order, each in the form scene.json records.

    A plain path: the file itself, or a folder's .hdr/.exr files (the folder as written joined with each name).
    `library:` / `bundled:` PATTERN: the .hdr/.exr files under that root, subfolders included, whose path
    relative to it matches PATTERN (fnmatch: `*` spans folders, so `*` is all, `indoor/*` one folder); a library
    that is the bundled set (none set) records its files as `bundled:NAME`, so a scene never names a library it
    did not use.
    """
    form, rest = _form(str(text))
    if not form:
        folder = Path(rest)
        if not folder.resolve().is_dir():
            return [rest] if folder.resolve().is_file() else []
        return [str(folder / p.name) for p in sorted(folder.resolve().iterdir()) if p.suffix.lower() in HDRI_SUFFIXES]
    root = _root(form)
    if form == "library" and hdri_library() is None:
        form = "bundled"
    if not root.is_dir():
        return []
    names = sorted(p.relative_to(root).as_posix() for p in root.rglob("*")
                   if p.suffix.lower() in HDRI_SUFFIXES and p.is_file())
    # fnmatch's * also matches '/': library:* is the whole library, subfolders included
    return [f"{form}:{name}" for name in names if fnmatch.fnmatchcase(name, rest or "*")]
NAMED_KINDS = ("rgb", "blackbody")   # plus every illuminant in materials/illuminants.yaml


def illuminants() -> dict[str, list]:
    return dict(read_yaml(MATERIALS_DIR / "illuminants.yaml"))


def camera_responses() -> dict[str, dict]:
    return dict(read_yaml(MATERIALS_DIR / "cameras.yaml"))


def spectrum_kinds() -> tuple[str, ...]:
    return (*NAMED_KINDS, *sorted(illuminants()))


