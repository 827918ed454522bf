"""Small hand-made mesh files with the defects real scans have, written into a test's tmp folder."""
from pathlib import Path

import numpy as np
import trimesh
from PIL import Image

QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]


def solid_png(path: Path, rgb, size=8) -> Path:
    """One dominant colour with darker stripes (a perfectly flat image would count as a placeholder)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    img = np.tile(np.asarray(rgb, dtype=np.float64), (size, size, 1))
    img[::2] *= 0.8
    Image.fromarray(img.astype(np.uint8)).save(path)
    return path


def two_material_plane(folder: Path) -> Path:
    """A 2 x 1 plane at z = 0 (in cm: 20 x 10): left half material `red` (texture), right half `green` (texture in a
    folder with spaces). MTL quirks: trailing whitespace, a `Tr` line, map_Kd options."""
    solid_png(folder / "red.png", (230, 20, 20))
    solid_png(folder / "tex dir" / "green tex.png", (20, 230, 20))
    (folder / "plane.mtl").write_text(
        "newmtl red\nKd 1 1 1\nTr 0.0\nmap_Kd red.png   \n\n"
        "newmtl green\nKd 1 1 1\nd 1\nmap_Kd -s 1 1 1 tex dir/green tex.png\t \n")
    v = [(-10, -5, 0), (0, -5, 0), (0, 5, 0), (-10, 5, 0), (0, -5, 0), (10, -5, 0), (10, 5, 0), (0, 5, 0)]
    lines = ["mtllib plane.mtl"] + [f"v {x} {y} {z}" for x, y, z in v]
    lines += [f"vt {u} {w}" for u, w in QUAD_UV]
    lines += ["usemtl red", "f 1/1 2/2 3/3", "f 1/1 3/3 4/4", "usemtl green", "f 5/1 6/2 7/3", "f 5/1 7/3 8/4"]
    path = folder / "plane.obj"
    path.write_text("\n".join(lines) + "\n")
    return path


def broken_cube_obj(folder: Path, name="broken_cube.obj") -> Path:
    """A 40 mm cube in millimetres, Y-up, origin 1 m away, with a NaN normal, a zero normal, non-unit normals,
    a degenerate face, a duplicated face, duplicate vertices, a flipped face and UV seams (split vertices)."""
    box = trimesh.creation.box(extents=(40, 40, 40))
    box.apply_translation((1000, 0, -500))
    tris = box.vertices[box.faces]                      # unwelded: every face has its own corners (UV-seam splits)
    vertices = tris.reshape(-1, 3)
    faces = np.arange(len(vertices)).reshape(-1, 3)
    faces[3] = faces[3][::-1]                           # inconsistent winding
    faces = np.vstack([faces, faces[:1], [[0, 0, 1]]])  # a duplicate face and a degenerate one
    normals = np.repeat(box.face_normals, 3, axis=0) * 3.0   # non-unit
    normals[0] = np.nan
    normals[1] = 0.0
    uv = np.tile(np.array(QUAD_UV[:3], float), (len(box.faces), 1))
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + [f"v {x} {y} {z}" for x, y, z in vertices[:2]]  # unused dups
    lines += [f"vn {x} {y} {z}" for x, y, z in normals] + [f"vt {u} {w}" for u, w in uv]
    lines += [f"f {a + 1}/{a + 1}/{a + 1} {b + 1}/{b + 1}/{b + 1} {c + 1}/{c + 1}/{c + 1}" for a, b, c in faces]
    path = folder / name
    path.write_text("\n".join(lines).replace("nan", "nan") + "\n")
    return path


def open_nonmanifold_obj(folder: Path) -> Path:
    """An open surface (a plane) with a fin: one edge shared by three faces."""
    v = [(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0), (0.05, 0, 0.05)]
    f = [(1, 2, 3), (1, 3, 4), (1, 3, 5)]
    path = folder / "fin.obj"
    path.write_text("\n".join([f"v {x} {y} {z}" for x, y, z in v] + [f"f {a} {b} {c}" for a, b, c in f]) + "\n")
    return path


def coloured_ply(folder: Path) -> Path:
    """A 6 cm icosphere PLY with per-vertex colours (red top, blue bottom), no UVs."""
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=0.03)
    colors = np.where(mesh.vertices[:, 2:3] > 0, [255, 0, 0, 255], [0, 0, 255, 255]).astype(np.uint8)
    mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=colors)
    path = folder / "ball.ply"
    mesh.export(path)
    return path


def two_body_glb(folder: Path) -> Path:
    """Two separate 5 cm boxes in one glTF binary, placed by the scene graph 10 cm apart."""
    scene = trimesh.Scene()
    for k, x in enumerate((-0.05, 0.05)):
        scene.add_geometry(trimesh.creation.box(extents=(0.05, 0.05, 0.05)), node_name=f"body{k}",
                           transform=trimesh.transformations.translation_matrix((x, 0, 0)))
    path = folder / "pair.glb"
    path.write_bytes(trimesh.exchange.gltf.export_glb(scene))
    return path


def stl_cylinder(folder: Path) -> Path:
    path = folder / "can.stl"
    trimesh.creation.cylinder(radius=0.03, height=0.1, sections=32).export(path)
    return path


def huge_texture_obj(folder: Path, size=600) -> Path:
    """A textured quad with a size x size texture (tests cap it lower)."""
    img = (np.indices((size, size)).sum(axis=0) % 2 * 255).astype(np.uint8)
    Image.fromarray(np.dstack([img] * 3)).save(folder / "big.png")
    (folder / "big.mtl").write_text("newmtl m\nmap_Kd big.png\n")
    lines = ["mtllib big.mtl", "v 0 0 0", "v 0.1 0 0", "v 0.1 0.1 0", "v 0 0.1 0"] + [f"vt {u} {w}" for u, w in QUAD_UV]
    lines += ["usemtl m", "f 1/1 2/2 3/3", "f 1/1 3/3 4/4"]
    path = folder / "big.obj"
    path.write_text("\n".join(lines) + "\n")
    return path


def missing_texture_obj(folder: Path) -> Path:
    (folder / "missing.mtl").write_text("newmtl m\nKd 0.2 0.4 0.6\nmap_Kd not_there.png\n")
    lines = ["mtllib missing.mtl", "v 0 0 0", "v 0.1 0 0", "v 0.1 0.1 0", "v 0 0.1 0.05"] + [f"vt {u} {w}" for u, w in QUAD_UV]
    lines += ["usemtl m", "f 1/1 2/2 3/3", "f 1/1 3/3 4/4", "f 1/1 2/2 4/4", "f 2/2 3/3 4/4"]
    path = folder / "missing.obj"
    path.write_text("\n".join(lines) + "\n")
    return path
