"""Import: a mesh file (or generated parts) in, a library entry out. Deterministic, and cached by content hash."""
from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import io
import logging
import time
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from PIL import Image

from datagen import durable
from datagen.assets.collision import convex_hulls
from datagen.assets.decimate import decimate_part
from datagen.assets.entry import MATERIAL_CLASS_NAMES, AssetEntry, ImportOptions, MassRecord, PartRecord
from datagen.assets.errors import AssetError
from datagen.assets.inertia import density_for, mass_properties
from datagen.assets.meshread import read_parts
from datagen.assets.mtl import referenced_files, safe_name
from datagen.assets.parts import Part
from datagen.assets.repair import fix_normals, position_index, repair_part, topology_report
from datagen.assets.storage import ENTRY_FILE, cache_dir, read_entry, write_entry
from datagen.assets.units import UNIT_SCALE, detect_units, up_rotation

log = logging.getLogger("datagen.assets")

IMPORTER_VERSION = "1"      # bump when import output changes for the same input, so caches are rebuilt
# the libraries whose releases can change an import's output for the same input: part of the cache key
MESH_LIBRARIES = ("trimesh", "pymeshlab", "numpy", "scipy")
GENERIC_NAMES = {"textured", "textured_simple", "textured_simple_reoriented", "model", "mesh", "meshes", "google_16k",
                 "scan", "untitled", "object", "obj", "models", "poisson", "tsdf", "nontextured"}
MATERIAL_HINTS = (("glass", "transparent"), ("clear", "transparent"), ("transparent", "transparent"),
                  ("film", "soft_plastic"), ("wrap", "soft_plastic"), ("clamshell", "hard_plastic"),
                  ("metal", "specular"), ("shiny", "specular"), ("glossy", "specular"), ("chrome", "specular"))


@dataclass(frozen=True)
class ImportResult:
    asset_id: str
    status: str            # imported | unchanged
    seconds: float
    entry: AssetEntry


def default_asset_id(path: Path) -> str:
    """File stem, or the nearest folder name when the stem is generic (ycb/cracker_box/textured.obj -> cracker_box)."""
    for name in [path.stem, *(p.name for p in path.parents)]:
        if name and safe_name(name) not in GENERIC_NAMES:
            return safe_name(name)
    return safe_name(path.stem)


def material_hint(text: str) -> str | None:
    text = text.lower()
    return next((cls for word, cls in MATERIAL_HINTS if word in text), None)


def _sha256_files(files: list[Path]) -> str:
    h = hashlib.sha256()
    for f in files:
        h.update(f.name.encode())
        h.update(hashlib.sha256(f.read_bytes()).digest())
    return h.hexdigest()


def source_files(path: Path) -> list[Path]:
    """The mesh file and what it pulls in (MTL and textures; a glTF's buffers and images)."""
    if path.suffix.lower() == ".obj":
        return [path, *referenced_files(path)]
    if path.suffix.lower() == ".gltf":
        extra = [p for p in sorted(path.parent.iterdir()) if p.suffix.lower() in (".bin", ".png", ".jpg", ".jpeg")]
        return [path, *extra]
    return [path]


@functools.lru_cache(maxsize=1)
def _library_versions() -> str:
    return ",".join(f"{name}={importlib.metadata.version(name)}" for name in MESH_LIBRARIES)


def import_key(source_sha256: str, options: ImportOptions) -> str:
    """Changes with the source bytes, the options, the importer and the mesh libraries' versions: an upgrade
    of trimesh re-imports instead of mixing meshes made by two versions."""
    key = f"{source_sha256}|{options.model_dump_json()}|{IMPORTER_VERSION}|{_library_versions()}"
    return hashlib.sha256(key.encode()).hexdigest()[:32]


def import_file(path: Path, options: ImportOptions, library: Path, asset_id: str | None = None) -> ImportResult:
    """Import one file into `library/ASSET_ID/`; unchanged files with unchanged options cost one hash."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(f"{path}: file not found")
    asset_id = safe_name(asset_id) if asset_id else default_asset_id(path)
    sha = _sha256_files(source_files(path))
    return import_source(lambda: read_parts(path), str(path), sha, options, library / asset_id, asset_id)


def import_source(read, source: str, sha: str, options: ImportOptions, folder: Path, asset_id: str) -> ImportResult:
    """Shared by file imports and generated assets: `read()` gives (parts in file units, warnings)."""
    t0 = time.perf_counter()
    key = import_key(sha, options)
    durable.recover(folder.parent, folder.name)   # an earlier import of it killed while replacing the entry
    if (folder / ENTRY_FILE).is_file():
        try:
            existing = read_entry(folder)
            if existing.import_key == key:
                return ImportResult(asset_id, "unchanged", time.perf_counter() - t0, existing)
        except AssetError:
            pass   # broken entry: rebuild it
    raw, warnings = read()
    counts: Counter = Counter()
    parts = [p for p in (repair_part(r, counts) for r in raw) if p is not None]
    if not parts:
        raise AssetError(f"{source}: no usable triangles after repair")
    flags = list(warnings) + [f for p in raw for f in p.flags]
    triangles_source = sum(p.triangles for p in raw)

    # units, up axis, recentring: one transform for the whole file, recorded
    rotation = up_rotation(options.up)
    points = np.vstack([p.vertices for p in parts]) @ rotation.T
    extent = float(np.ptp(points, axis=0).max())
    if extent <= 0:
        raise AssetError(f"{source}: all vertices coincide")
    if options.target_size is not None:
        units, scale = "scaled", options.target_size / extent
    else:
        units = detect_units(extent, source) if options.units == "auto" else options.units
        scale = UNIT_SCALE[units]
    centre = (points.min(axis=0) + points.max(axis=0)) / 2 * scale
    to_asset = np.eye(4)
    to_asset[:3, :3] = scale * rotation
    to_asset[:3, 3] = -centre
    parts = [replace(p, vertices=p.vertices @ to_asset[:3, :3].T + to_asset[:3, 3],
                     normals=None if p.normals is None else (p.normals.astype(np.float64) @ rotation.T).astype(np.float32))
             for p in parts]

    # render mesh: share the triangle budget by part size, keep UVs, recompute normals where decimated
    total = sum(p.triangles for p in parts)
    decimated = []
    for p in parts:
        budget = max(int(options.triangle_budget * p.triangles / total), 12)
        d = decimate_part(p, budget)
        decimated.append(fix_normals(d, Counter()) if d is not p else p)
    parts = decimated

    textures, records = {}, []
    for k, p in enumerate(parts):
        tex_name, tex_size = None, None
        if p.texture is not None:
            data, tex_size, note = _encode_texture(p.texture, options.texture_cap)
            if note:
                flags.append(f"part {p.name!r}: {note}")
            tex_name = f"part{k}.png"
            textures[k] = data
        records.append(PartRecord(name=p.name, triangles=p.triangles, texture=tex_name, texture_size=tex_size,
                                  vertex_colors=p.colors is not None, base_color=p.base_color, opacity=p.opacity,
                                  material_class=p.material_class))

    category = safe_name(options.category) if options.category else asset_id   # unknown: one class per asset
    hulls = _collision(parts, options, source, flags)
    density = options.density or density_for(category)
    mp = mass_properties(hulls, density)
    for p in parts:
        topo = topology_report(p)
        for name, n in topo.items():
            counts[name] += n
    all_v = np.vstack([p.vertices for p in parts])
    lo, hi = all_v.min(axis=0), all_v.max(axis=0)
    entry = AssetEntry(
        asset_id=asset_id, category=category, tags=tuple(options.tags), source=source, source_sha256=sha,
        license=options.license, import_key=key, options=options, units=units,
        source_to_asset=tuple(tuple(float(x) for x in row) for row in to_asset),
        dimensions=tuple(float(x) for x in hi - lo), bounds=(tuple(map(float, lo)), tuple(map(float, hi))),
        triangles_source=triangles_source, triangles_render=sum(p.triangles for p in parts), parts=tuple(records),
        collision_method=options.collision, collision_hulls=len(hulls),
        mass=MassRecord(mass=mp.mass, density=density, volume=mp.volume, com=tuple(map(float, mp.com)),
                        inertia=tuple(map(float, mp.inertia)), axes=tuple(tuple(map(float, r)) for r in mp.axes.T)),
        default_material_class=_material_class(options, category, parts),
        repairs={k: int(v) for k, v in sorted(counts.items()) if v}, flags=tuple(flags), importer_version=IMPORTER_VERSION,
    )
    write_entry(folder, entry, parts, textures, hulls)
    seconds = time.perf_counter() - t0
    log.info("imported %s: %d -> %d triangles, %d hulls, %.3g kg, %.1f s%s", asset_id, triangles_source,
             entry.triangles_render, len(hulls), mp.mass, seconds, f" ({len(flags)} flag(s))" if flags else "")
    return ImportResult(asset_id, "imported", seconds, entry)


def _encode_texture(image: np.ndarray, cap: int) -> tuple[bytes, tuple[int, int], str | None]:
    img = Image.fromarray(image)
    note = None
    if max(img.size) > cap:
        before = img.size
        factor = cap / max(img.size)
        img = img.resize((max(1, round(img.width * factor)), max(1, round(img.height * factor))), Image.LANCZOS)
        note = f"texture downscaled from {before[0]}x{before[1]} to {img.width}x{img.height} (cap {cap})"
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=False)
    return buf.getvalue(), img.size, note


def _collision(parts: list[Part], options: ImportOptions, source: str, flags: list[str]) -> list[np.ndarray]:
    vertices = np.vstack([p.vertices for p in parts])
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    faces = np.vstack([p.faces + o for p, o in zip(parts, offsets)])
    pos = position_index(vertices)             # welded, so CoACD sees one surface, not UV-seam islands
    welded = np.zeros((pos.max() + 1, 3))
    welded[pos] = vertices
    try:
        hulls = convex_hulls(welded, pos[faces], options.collision, options.collision_quality, cache_dir() / "collision")
    except Exception as e:  # noqa: BLE001 - decomposition failure: fall back, and say so in the entry
        flags.append(f"convex decomposition failed ({type(e).__name__}: {e}); one convex hull used")
        log.warning("%s: convex decomposition failed (%s); using its convex hull", source, e)
        hulls = convex_hulls(welded, pos[faces], "hull", options.collision_quality, None)
    return hulls


def _material_class(options: ImportOptions, category: str, parts: list[Part]) -> int:
    if options.material_class != "auto":
        return MATERIAL_CLASS_NAMES[options.material_class]
    hint = material_hint(f"{category} {' '.join(options.tags)}")
    if hint:
        return MATERIAL_CLASS_NAMES[hint]
    if min(p.opacity for p in parts) < 0.5:
        return MATERIAL_CLASS_NAMES["transparent"]
    return MATERIAL_CLASS_NAMES["diffuse"]
