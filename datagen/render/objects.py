"""Plain scene dicts -> Mitsuba objects.

scene_dict.py, emitters.py and materials.py build plain data: numbers, strings, lists, numpy arrays, and
references by name. This module is where they become Mitsuba's: a `to_world` is a list of transform steps
(["matrix", 4x4] first, or ["translate", v], ["scale", v], ["rotate", axis, degrees], ["look_at", origin, target,
up]) applied in order to the identity; a `bitmap` array becomes an mi.Bitmap; a bitmap texture naming a
`filename` is an asset's image, loaded once per process; a {"type": "mesh"} node (vertex_positions,
vertex_normals, faces, optional vertex_texcoords and vertex_color, its bsdf and optionally an area emitter)
becomes an mi.Mesh. Every other
node is handed to mi.load_dict as it is. Needs an active variant.
"""
from __future__ import annotations

from functools import lru_cache

import mitsuba as mi
import numpy as np

MESH = "mesh"
MESH_BUFFERS = ("vertex_positions", "vertex_normals", "faces", "vertex_texcoords")
# Dr.Jit reads a numpy buffer in place and compiles a packet gather (two uv floats at once) only when its address
# is a multiple of the vector width (32 bytes on AVX2), else separate gathers: the same mesh would get other
# kernel code depending on where malloc put its array, and a later scene would recompile the path tracer
BUFFER_ALIGNMENT = 64


def transform(steps: list) -> "mi.ScalarTransform4f":
    """The transform of a plain `to_world`: its steps applied in order (Mitsuba's own chained calls)."""
    t = mi.ScalarTransform4f()
    for k, (op, *args) in enumerate(steps):
        if op == "matrix":
            if k:
                raise ValueError("a to_world 'matrix' step must come first")
            t = mi.ScalarTransform4f(args[0])
        elif op == "look_at":
            origin, target, up = args
            t = t.look_at(origin=origin, target=target, up=up)
        else:
            t = getattr(t, op)(*args)
    return t


@lru_cache(maxsize=64)
def asset_texture(filename: str, variant: str):
    """An asset's texture image, loaded once per process and shared by every scene that shows it: reading a
    512x512 PNG and turning it into spectral coefficients takes ~30 ms, a few times per scene."""
    return mi.load_dict({"type": "bitmap", "filename": filename, "filter_type": "bilinear"})


def is_asset_texture(node) -> bool:
    return isinstance(node, dict) and node.get("type") == "bitmap" and "filename" in node


def mesh(node: dict):
    """A Mitsuba mesh of a plain mesh node, with its BSDF loaded first."""
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(to_objects(node["bsdf"]))
    if "emitter" in node:     # a ceiling panel (emitters.panel_dict)
        props["emitter"] = mi.load_dict(to_objects(node["emitter"]))
    vertices, faces = node["vertex_positions"], node["faces"]
    result = mi.Mesh(node["name"], len(vertices), len(faces), props=props, has_vertex_normals=True,
                     has_vertex_texcoords="vertex_texcoords" in node)
    params = mi.traverse(result)
    # the buffers' own types: flat JIT arrays on llvm/cuda, dr.scalar.ArrayX* on scalar variants
    for key in MESH_BUFFERS:
        if key in node:
            params[key] = type(params[key])(aligned(node[key].ravel()))
    params.update()
    if "vertex_color" in node:
        result.add_attribute("vertex_color", 3, node["vertex_color"].ravel().tolist())
    return result


def aligned(array: np.ndarray) -> np.ndarray:
    """A contiguous copy of a 1-D array whose data starts on a BUFFER_ALIGNMENT-byte boundary."""
    raw = np.empty(array.nbytes + BUFFER_ALIGNMENT, dtype=np.uint8)
    start = -raw.ctypes.data % BUFFER_ALIGNMENT
    out = raw[start:start + array.nbytes].view(array.dtype)
    out[:] = array
    return out


def to_objects(node, key: str | None = None):
    """The same dict with Mitsuba objects where Mitsuba needs them (see the module docstring)."""
    if isinstance(node, dict):
        if node.get("type") == MESH:
            return mesh(node)
        if is_asset_texture(node):
            return asset_texture(node["filename"], mi.variant())
        if node.get("type") == "bitmap" and isinstance(node.get("bitmap"), np.ndarray):
            # loaded here, once, like a mesh's BSDF: Mitsuba converts an mi.Bitmap in place as it loads it (to
            # spectral coefficients), so one handed to a second mi.load_dict (the paired scene without barriers
            # shares this dict) would be converted again: measured, a grey floor rendered blue
            return mi.load_dict({k: to_objects(v, k) for k, v in node.items()})
        return {k: to_objects(v, k) for k, v in node.items()}
    if key in ("to_world", "to_uv") and isinstance(node, list):
        return transform(node)
    if key == "bitmap" and isinstance(node, np.ndarray):
        return mi.Bitmap(node)
    return node
