"""Where the repository's data files live (datagen runs from a checkout: `make setup` installs it editable)."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
MATERIALS_DIR = ROOT / "materials"      # material families (*.yaml), illuminant and camera spectra


@lru_cache(maxsize=None)
def read_yaml(path: Path) -> object:
    """A bundled YAML file, parsed once per process (they are read-only data)."""
    return yaml.safe_load(Path(path).read_text())


NAMED_KINDS = ("rgb", "blackbody")   # plus every illuminant in materials/illuminants.yaml


def illuminants() -> dict[str, list]:
    return dict(read_yaml(MATERIALS_DIR / "illuminants.yaml"))


def camera_responses() -> dict[str, dict]:
    return dict(read_yaml(MATERIALS_DIR / "cameras.yaml"))


def spectrum_kinds() -> tuple[str, ...]:
    return (*NAMED_KINDS, *sorted(illuminants()))


