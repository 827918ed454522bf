"""A forgiving reader for Wavefront MTL files: the fields we use, with the quirks real scans have.

trimesh reads the geometry; we read the materials ourselves so that trailing whitespace, `Tr` versus `d`,
`map_Kd` options and texture paths with spaces all come out right.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

# map_* options and how many values each takes (MTL spec); anything after them is the file name
_MAP_OPTIONS = {"-blendu": 1, "-blendv": 1, "-bm": 1, "-boost": 1, "-cc": 1, "-clamp": 1, "-imfchan": 1,
                "-mm": 2, "-o": 3, "-s": 3, "-t": 3, "-texres": 1, "-type": 1}


@dataclass(frozen=True)
class MtlMaterial:
    name: str
    diffuse: tuple[float, float, float] = (0.7, 0.7, 0.7)
    opacity: float = 1.0
    texture: str | None = None          # map_Kd as written (relative to the MTL file)


def _map_path(args: list[str]) -> str | None:
    k = 0
    while k < len(args) and args[k].lower() in _MAP_OPTIONS:
        k += 1 + _MAP_OPTIONS[args[k].lower()]
    name = " ".join(args[k:]).strip()
    return name or None


def parse_mtl(text: str) -> dict[str, MtlMaterial]:
    materials: dict[str, dict] = {}
    current: dict | None = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        key, _, rest = line.partition(" ")
        key, args = key.lower(), rest.split()
        if key == "newmtl":
            current = materials.setdefault(rest.strip(), {"name": rest.strip()})
        elif current is None:
            continue
        elif key == "kd" and len(args) >= 3:
            current["diffuse"] = tuple(min(max(float(a), 0.0), 1.0) for a in args[:3])
        elif key == "d" and args:
            current["opacity"] = min(max(float(args[-1]), 0.0), 1.0)
        elif key == "tr" and args and "opacity" not in current:   # Tr is 1 - d; d wins when both are given
            current["opacity"] = 1.0 - min(max(float(args[-1]), 0.0), 1.0)
        elif key == "map_kd":
            current["texture"] = _map_path(rest.split())
    return {name: MtlMaterial(**m) for name, m in materials.items()}


def mtl_files(obj_path: Path) -> list[Path]:
    """MTL files named by `mtllib` lines (a name may contain spaces), relative to the OBJ."""
    found = []
    with obj_path.open("r", errors="replace") as f:
        for line in f:
            if line.startswith("mtllib"):
                name = line[len("mtllib"):].strip()
                if name:
                    found.append(obj_path.parent / name)
    return found


def find_texture(mtl_dir: Path, name: str) -> Path | None:
    """The texture file an MTL names: as written, with backslashes fixed, or by case-insensitive file name."""
    candidates = [mtl_dir / name, mtl_dir / name.replace("\\", "/"), mtl_dir / Path(name.replace("\\", "/")).name]
    for c in candidates:
        if c.is_file():
            return c
    wanted = Path(name.replace("\\", "/")).name.lower()
    for c in mtl_dir.rglob("*"):
        if c.is_file() and c.name.lower() == wanted:
            return c
    return None


def read_materials(obj_path: Path) -> tuple[dict[str, MtlMaterial], dict[str, Path], list[str]]:
    """(materials by name, texture file by material name, warnings) for an OBJ file."""
    materials: dict[str, MtlMaterial] = {}
    textures: dict[str, Path] = {}
    warnings: list[str] = []
    for mtl in mtl_files(obj_path):
        if not mtl.is_file():
            warnings.append(f"material library {mtl.name!r} not found")
            continue
        for name, m in parse_mtl(mtl.read_text(errors="replace")).items():
            materials[name] = m
            if m.texture:
                found = find_texture(mtl.parent, m.texture)
                if found is None:
                    warnings.append(f"texture {m.texture!r} of material {name!r} not found")
                else:
                    textures[name] = found
    return materials, textures, warnings


def referenced_files(obj_path: Path) -> list[Path]:
    """Every file an OBJ depends on (MTLs and textures that exist), for content hashing."""
    files = [p for p in mtl_files(obj_path) if p.is_file()]
    _, textures, _ = read_materials(obj_path)
    return files + sorted(set(textures.values()))


_SAFE = re.compile(r"[^a-z0-9_]+")


def safe_name(text: str) -> str:
    return _SAFE.sub("_", text.lower()).strip("_") or "unnamed"
