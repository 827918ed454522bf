"""Batch import lists: a TSV/CSV table with a header row naming, per object, its file and optional metadata.

Recognised columns (others are ignored): `path` or `local_path` (relative to the table), `id` or `object_id`,
`category` (text in parentheses is a description: "can (shiny metal)" -> category "can", material hint
specular), `license`, `units`, `up`, `material_class`, `tags` (comma separated). Rows whose file is not a mesh
(HDRIs, URDF/SDF containers) are skipped with a log line.
"""
from __future__ import annotations

import csv
import logging
import re
from dataclasses import dataclass
from pathlib import Path

from datagen.assets.errors import AssetError
from datagen.assets.meshread import MESH_SUFFIXES
from datagen.assets.mtl import safe_name

log = logging.getLogger("datagen.assets")


@dataclass(frozen=True)
class ManifestRow:
    path: Path
    asset_id: str | None
    fields: dict                 # ImportOptions fields given by the row
    description: str = ""        # parenthesised category text, for material hints


def _category(text: str) -> tuple[str, str]:
    m = re.match(r"^\s*([^()]*)(?:\((.*)\))?", text)
    name, desc = (m.group(1) or "").strip(), (m.group(2) or "").strip()
    return safe_name(name), desc


def read_manifest(path: Path) -> list[ManifestRow]:
    try:
        text = path.read_text()
    except OSError as e:
        raise AssetError(f"{path}: cannot read the import list ({e})") from None
    dialect = "excel-tab" if path.suffix.lower() in (".tsv", ".tab") or "\t" in text.splitlines()[0] else "excel"
    reader = csv.DictReader(text.splitlines(), dialect=dialect)
    cols = set(reader.fieldnames or ())
    path_col = next((c for c in ("path", "local_path") if c in cols), None)
    if path_col is None:
        raise AssetError(f"{path}: header needs a `path` or `local_path` column; found {sorted(cols)}")
    rows = []
    for n, row in enumerate(reader, start=2):
        rel = (row.get(path_col) or "").strip()
        if not rel:
            raise AssetError(f"{path}: line {n}: `{path_col}` is empty")
        file = path.parent / rel
        if file.suffix.lower() not in MESH_SUFFIXES:
            log.info("%s: line %d: %s is not a mesh file (%s); skipped", path.name, n, rel, ", ".join(MESH_SUFFIXES))
            continue
        fields: dict = {}
        desc = ""
        if row.get("category"):
            fields["category"], desc = _category(row["category"])
        for col in ("license", "units", "up", "material_class"):
            if (row.get(col) or "").strip():
                fields[col] = row[col].strip()
        if (row.get("tags") or "").strip():
            fields["tags"] = tuple(t.strip() for t in row["tags"].split(",") if t.strip())
        if fields.get("units") not in (None, "m", "cm", "mm", "auto"):
            raise AssetError(f"{path}: line {n}: units: expected m, cm, mm or auto, got {fields['units']!r}")
        asset_id = (row.get("id") or row.get("object_id") or "").strip() or None
        rows.append(ManifestRow(file, asset_id, fields, desc))
    return rows
