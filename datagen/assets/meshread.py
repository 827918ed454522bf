"""Read a mesh file (OBJ+MTL, PLY, STL, GLB/glTF, OFF) into Parts in file units, as they are: repair comes later."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import trimesh
from PIL import Image

from datagen.assets.errors import AssetError
from datagen.assets.mtl import MtlMaterial, read_materials
from datagen.assets.parts import Part

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".glb", ".gltf", ".off")


def _file_normals(mesh: trimesh.Trimesh) -> np.ndarray | None:
    # trimesh keeps normals read from the file in its cache; asking `vertex_normals` would compute new ones
    normals = mesh._cache.cache.get("vertex_normals")
    if normals is None or len(normals) != len(mesh.vertices):
        return None
    return np.asarray(normals, dtype=np.float64)


def _rgb8(image) -> np.ndarray:
    if not isinstance(image, Image.Image):
        image = Image.fromarray(np.asarray(image))
    return np.asarray(image.convert("RGB"), dtype=np.uint8)


def _srgb(color) -> tuple[float, float, float]:
    c = np.asarray(color, dtype=np.float64).ravel()[:3]
    if c.max() > 1.0:   # trimesh gives uint8 colours
        c = c / 255.0
    return tuple(float(x) for x in np.clip(c, 0.0, 1.0))


def _appearance(mesh: trimesh.Trimesh, mtl: dict[str, MtlMaterial], textures: dict[str, Path]) -> dict:
    """uv, texture, colours, base colour and opacity of one trimesh geometry, plus flags."""
    out: dict = {"flags": []}
    visual = mesh.visual
    if visual.kind == "vertex":
        colors = np.asarray(visual.vertex_colors, dtype=np.float64)
        out["colors"] = colors[:, :3] / 255.0
        return out
    if visual.kind == "face":
        out["base_color"] = _srgb(np.asarray(visual.face_colors, dtype=np.float64).mean(axis=0))
        return out
    if not isinstance(visual, trimesh.visual.TextureVisuals):
        return out
    material = visual.material
    name = getattr(material, "name", None)
    uv = visual.uv
    image = None
    if isinstance(material, trimesh.visual.material.PBRMaterial):
        image = material.baseColorTexture
        if material.baseColorFactor is not None:
            out["base_color"] = _srgb(material.baseColorFactor)
            if len(material.baseColorFactor) == 4:
                out["opacity"] = float(np.asarray(material.baseColorFactor)[3] / (255.0 if np.asarray(material.baseColorFactor).max() > 1 else 1.0))
    else:
        image = getattr(material, "image", None)
        if getattr(material, "diffuse", None) is not None:
            out["base_color"] = _srgb(material.diffuse)
    if name in mtl:     # our own MTL reading is the authority for OBJ
        m = mtl[name]
        out["base_color"], out["opacity"] = m.diffuse, m.opacity
        if image is None and name in textures:
            image = Image.open(textures[name])   # e.g. a path with spaces that trimesh could not follow
        if m.texture and name not in textures:
            out["flags"].append(f"missing texture {m.texture!r} (material {name!r}): plain colour used")
            image = None
    if image is not None and uv is not None and len(uv) == len(mesh.vertices):
        out["texture"] = _rgb8(image)
        out["uv"] = np.asarray(uv, dtype=np.float64)
    elif image is not None:
        out["flags"].append(f"texture of material {name!r} has no texture coordinates: plain colour used")
    return out


def obj_vertex_colors(path: Path) -> dict[tuple, np.ndarray]:
    """Colours appended to `v` lines (`v x y z r g b`, a common scanner extension), keyed by rounded position.

    trimesh drops them when a mesh also has textures; keyed by position they survive its re-indexing."""
    colours = {}
    with path.open("r", errors="replace") as f:
        for line in f:
            if line.startswith("v "):
                values = line.split()[1:]
                if len(values) >= 6:
                    xyz = tuple(round(float(v), 6) for v in values[:3])
                    colours[xyz] = np.array([float(v) for v in values[3:6]])
    return colours


def _is_placeholder(image: np.ndarray) -> bool:
    """A texture with one flat colour carries no detail (scanners write e.g. an all-black 'occluded' image)."""
    return bool(np.ptp(image.reshape(-1, 3), axis=0).max() <= 2)


def _with_vertex_colors(part: Part, colours: dict[tuple, np.ndarray]) -> Part:
    found = [colours.get(tuple(round(float(x), 6) for x in v)) for v in part.vertices]
    if any(c is None for c in found):
        return part
    c = np.asarray(found, dtype=np.float64)
    return replace(part, colors=c / 255.0 if c.max() > 1.0 else c)


def _fix_placeholder_texture(part: Part, colours: dict) -> Part:
    if part.texture is None or not _is_placeholder(part.texture):
        return part
    flat = tuple(float(x) / 255.0 for x in part.texture.reshape(-1, 3)[0])
    coloured = _with_vertex_colors(part, colours) if colours else part
    if coloured.colors is not None:
        note = f"texture of {part.name!r} is one flat colour {flat}: per-vertex colours used instead"
        return replace(coloured, texture=None, uv=None, flags=part.flags + (note,))
    note = f"texture of {part.name!r} is one flat colour: used as a plain colour"
    return replace(part, texture=None, uv=None, base_color=flat, flags=part.flags + (note,))


def read_parts(path: Path) -> tuple[list[Part], list[str]]:
    """Parts of a mesh file in its own units and axes, and warnings. Raises AssetError if it has no triangles."""
    path = Path(path)
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise AssetError(f"{path}: unsupported format {path.suffix!r}; expected one of {', '.join(MESH_SUFFIXES)}")
    if not path.is_file():
        raise AssetError(f"{path}: file not found")
    warnings: list[str] = []
    mtl, textures = {}, {}
    if path.suffix.lower() == ".obj":
        mtl, textures, warnings = read_materials(path)
    try:
        loaded = trimesh.load(path, process=False)
    except Exception as e:  # noqa: BLE001 - any reader failure makes the file unusable
        # trimesh's own errors on a damaged file are about its internals (e.g. UnboundLocalError): say what failed
        raise AssetError(f"{path}: not a readable {path.suffix[1:].upper()} file (the reader failed with "
                         f"{type(e).__name__}: {e})") from e
    # a scene's graph places each geometry; dump() applies those transforms (glTF nodes, several bodies)
    meshes = loaded.dump() if isinstance(loaded, trimesh.Scene) else [loaded]
    parts = []
    for k, mesh in enumerate(m for m in meshes if isinstance(m, trimesh.Trimesh)):
        if len(mesh.faces) == 0:
            continue
        look = _appearance(mesh, mtl, textures)
        name = getattr(getattr(mesh.visual, "material", None), "name", None) or mesh.metadata.get("name") or f"part{k}"
        parts.append(Part(name=str(name), vertices=np.asarray(mesh.vertices, dtype=np.float64),
                          faces=np.asarray(mesh.faces, dtype=np.int64), normals=_file_normals(mesh),
                          uv=look.get("uv"), colors=look.get("colors"), texture=look.get("texture"),
                          base_color=look.get("base_color", (0.7, 0.7, 0.7)), opacity=look.get("opacity", 1.0),
                          flags=tuple(look["flags"])))
    if not parts:
        raise AssetError(f"{path}: no triangles (point cloud or empty file)")
    colours = obj_vertex_colors(path) if path.suffix.lower() == ".obj" else {}
    if colours:
        # untextured parts take the file's vertex colours; textured ones keep their texture
        parts = [_with_vertex_colors(p, colours) if p.texture is None and p.colors is None else p for p in parts]
    parts = [_fix_placeholder_texture(p, colours) for p in parts]
    return parts, warnings
