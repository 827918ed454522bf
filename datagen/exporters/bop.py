"""`datagen export bop`: scenes -> the BOP 6D-pose format (one BOP scene per datagen scene, one image per view,
items only), for pose estimators built on the BOP toolkit.

OUT/{split}_pbr/{scene:06d}/rgb/{im:06d}.png, depth/{im:06d}.png, mask/, mask_visib/{im:06d}_{k:06d}.png,
scene_camera.json, scene_gt.json, scene_gt_info.json;  OUT/models/obj_{id:06d}.ply, models_info.json;
OUT/obj_ids.json. BOP works in millimetres: translations, depth and models are converted from metres.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import trimesh

from datagen.assets import load_catalog
from datagen.exporters.base import (
    READ_ERRORS,
    ExportSummary,
    Skip,
    Unit,
    camera,
    read_channel,
    read_rgb,
    require,
    run_export,
)
from datagen.geometry.objects import object_geometry
from datagen.scene_dir import schema
from datagen.scene_dir.imageio import read_png, write_png
from datagen.spec.models import ObjectSpec

DEPTH_SCALE = 0.1          # mm per depth-PNG unit: 0.1 mm steps, at most 6.5535 m
SPLITS = {"train": "train_pbr", "val": "val_pbr", "test": "test_pbr"}
NEAR = 1e-3                # m: triangles closer to the camera plane than this are left out of the silhouette


def model_key(obj: dict) -> str:
    """One BOP object per distinct shape: the asset id for catalog meshes at scale 1; primitives (whose size the
    recipe draws per instance) and rescaled meshes get their dimensions appended."""
    key = obj["asset_id"]
    prim = obj.get("primitive")
    if prim:
        dims = [f"{k}={'x'.join(f'{x:.6g}' for x in np.ravel(v))}" for k, v in sorted(prim.items())
                if k != "type" and v is not None]
        key += f"@{prim['type']}:" + ",".join(dims)
    if float(obj.get("scale", 1.0)) != 1.0:
        key += f"@scale={float(obj['scale']):.6g}"
    return key


def _row_spans(tris: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For triangles (P x 3 x 2, x y) paired with rows y (P,): the x range where row y crosses the triangle."""
    lo, hi = np.full(len(y), np.inf), np.full(len(y), -np.inf)
    for i in range(3):
        p, q = tris[:, i], tris[:, (i + 1) % 3]
        dy = q[:, 1] - p[:, 1]
        crosses = (np.minimum(p[:, 1], q[:, 1]) <= y) & (y <= np.maximum(p[:, 1], q[:, 1])) & (dy != 0)
        x = p[:, 0] + (y - p[:, 1]) * (q[:, 0] - p[:, 0]) / np.where(dy == 0, 1, dy)
        for cand, ok in ((x, crosses), (p[:, 0], p[:, 1] == y)):   # a vertex on the row counts (flat edges)
            lo, hi = np.where(ok, np.minimum(lo, cand), lo), np.where(ok, np.maximum(hi, cand), hi)
    return lo, hi


def silhouette(vertices: np.ndarray, faces: np.ndarray, K: np.ndarray, m2c: np.ndarray, size: tuple[int, int]
               ) -> tuple[np.ndarray, tuple[int, int]]:
    """The model's full (unoccluded) mask: every pixel whose centre lies inside a projected triangle, which is
    what one ray per pixel centre sees of the mesh. Returned on a window of the image extended by one image size
    on every side (BOP's bbox_obj may reach outside the image), with the window's origin in image pixels."""
    w, h = size
    p = vertices @ m2c[:3, :3].T + m2c[:3, 3]
    faces = faces[(p[faces, 2] > NEAR).all(axis=1)]
    if len(faces) == 0:
        return np.zeros((0, 0), bool), (0, 0)
    uv = (p @ K.T)[:, :2] / p[:, 2:3]
    tris = uv[faces]
    x0, y0 = np.maximum(np.ceil(tris.min(axis=(0, 1))), (-w, -h)).astype(int)
    x1, y1 = np.minimum(np.floor(tris.max(axis=(0, 1))), (2 * w - 1, 2 * h - 1)).astype(int)
    if x1 < x0 or y1 < y0:
        return np.zeros((0, 0), bool), (0, 0)
    top = np.maximum(np.ceil(tris[:, :, 1].min(axis=1)), y0).astype(int)
    rows = np.maximum(np.minimum(np.floor(tris[:, :, 1].max(axis=1)), y1).astype(int) - top + 1, 0)
    tri = np.repeat(np.arange(len(tris)), rows)
    y = top[tri] + np.arange(len(tri)) - np.repeat(np.cumsum(rows) - rows, rows)
    lo, hi = _row_spans(tris[tri], y.astype(float))
    start = np.clip(np.ceil(lo), x0, x1 + 1).astype(int) - x0
    stop = np.clip(np.floor(hi) + 1, x0, x1 + 1).astype(int) - x0
    ok = start < stop
    diff = np.zeros((y1 - y0 + 1, x1 - x0 + 2), np.int32)     # +1 at each span's start, -1 after its end
    np.add.at(diff, (y[ok] - y0, start[ok]), 1)
    np.add.at(diff, (y[ok] - y0, stop[ok]), -1)
    return np.cumsum(diff, axis=1)[:, :-1] > 0, (int(x0), int(y0))


def bbox(mask: np.ndarray, offset: tuple[int, int] = (0, 0)) -> list[int]:
    """[x, y, w, h] of a mask ([-1, -1, -1, -1] when empty), shifted by -offset."""
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return [-1, -1, -1, -1]
    x, y = int(xs.min()), int(ys.min())
    return [x - offset[0], y - offset[1], int(xs.max()) - x + 1, int(ys.max()) - y + 1]


def gt_info(window: np.ndarray, origin: tuple[int, int], visib: np.ndarray, depth_valid: np.ndarray
            ) -> tuple[dict, np.ndarray]:
    """BOP's scene_gt_info entry and the in-image full mask: the silhouette (a window at origin) united with the
    visible mask, so a visible pixel always counts as part of the object."""
    h, w = visib.shape
    canvas = np.zeros((3 * h, 3 * w), bool)      # the image extended by its size on every side
    x, y = origin[0] + w, origin[1] + h
    canvas[y:y + window.shape[0], x:x + window.shape[1]] = window
    canvas[h:2 * h, w:2 * w] |= visib
    full = canvas[h:2 * h, w:2 * w]
    n_all, n_visib = int(full.sum()), int(visib.sum())
    return {"bbox_obj": bbox(canvas, (w, h)), "bbox_visib": bbox(visib), "px_count_all": n_all,
            "px_count_valid": int((full & depth_valid).sum()), "px_count_visib": n_visib,
            "visib_fract": n_visib / n_all if n_all else 0.0}, full


def ply_bytes(vertices_mm: np.ndarray, faces: np.ndarray, normals: np.ndarray | None) -> bytes:
    """Binary little-endian PLY as the BOP toolkit's inout.load_ply reads it (x y z [nx ny nz], vertex_indices)."""
    props = ["x", "y", "z"] + (["nx", "ny", "nz"] if normals is not None else [])
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(vertices_mm)}",
              *(f"property float {p}" for p in props), f"element face {len(faces)}",
              "property list uchar int vertex_indices", "end_header"]
    columns = [vertices_mm] + ([normals] if normals is not None else [])
    vertex = np.ascontiguousarray(np.hstack(columns), dtype="<f4")
    face = np.zeros(len(faces), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face["n"], face["i"] = 3, faces
    return ("\n".join(header) + "\n").encode() + vertex.tobytes() + face.tobytes()


def model_info(vertices_mm: np.ndarray) -> dict:
    """models_info.json entry: diameter (largest vertex distance, found among the convex hull's vertices),
    bounding box min and size, all in mm."""
    hull = np.asarray(trimesh.convex.convex_hull(vertices_mm).vertices)
    diameter = max(float(np.linalg.norm(hull - v, axis=1).max()) for v in hull)
    lo, hi = vertices_mm.min(axis=0), vertices_mm.max(axis=0)
    info = {"diameter": diameter}
    for axis, a, b in zip("xyz", lo, hi):
        info[f"min_{axis}"], info[f"size_{axis}"] = float(a), float(b - a)
    return info


class _Bop:
    """The state of one export: the catalog, the object ids and each object's mesh (read once)."""

    def __init__(self, catalog, obj_ids: dict[str, int]):
        self.catalog = catalog
        self.keys: set[str] = set()
        self.previous = dict(obj_ids)
        self.ids: dict[str, int] | None = None
        self.meshes: dict[str, tuple] = {}        # shape key -> (vertices m, faces, normals)
        self.used: dict[str, tuple] = {}          # the shapes of the scenes written

    def plan(self, scene: Path, spec: dict) -> list[Unit]:
        items = [o for o in spec.get("objects", []) if o.get("role") == "item"]
        if not items:
            raise Skip("has no items (role 'item')")
        for v in spec["views"]:
            require(scene / v, [schema.CAMERA_JSON, schema.RGB, schema.DEPTH, schema.INSTANCE], scene)
        self.keys.update(model_key(o) for o in items)
        return [Unit(scene.name, scene, scene, tuple(spec["views"]), spec)]

    def obj_id(self, key: str) -> int:
        """Ids from a given obj_ids.json are kept; new shapes follow in sorted order (fixed once writing starts)."""
        if self.ids is None:
            self.ids = dict(self.previous)
            for k in sorted(self.keys - set(self.ids)):
                self.ids[k] = max(self.ids.values(), default=0) + 1
        return self.ids[key]

    def mesh(self, obj: dict) -> tuple:
        key = model_key(obj)
        if key not in self.meshes:

            try:
                parts = object_geometry(ObjectSpec.model_validate(obj), self.catalog).parts
            except (*READ_ERRORS, ImportError) as e:
                raise Skip(f"object {obj['instance_id']} ({obj['asset_id']}): no model: {e}") from None
            offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
            normals = None if any(p.normals is None for p in parts) else np.vstack([p.normals for p in parts])
            self.meshes[key] = (np.vstack([p.vertices for p in parts]),
                                np.vstack([p.faces + o for p, o in zip(parts, offsets)]), normals)
        return self.meshes[key]

    def load(self, unit: Unit) -> dict:
        items = [o for o in unit.spec["objects"] if o.get("role") == "item"]
        views = []
        for v in unit.views:
            vdir = unit.scene / v
            cam = camera(vdir)
            views.append({"K": np.asarray(cam["K"], float), "w2c": np.asarray(cam["world_to_camera"], float),
                          "size": (int(cam["width"]), int(cam["height"])), "rgb": read_rgb(vdir / schema.RGB),
                          "depth": read_channel(vdir / schema.DEPTH, schema.DEPTH_CHANNEL), "instance": read_png(vdir / schema.INSTANCE)})
        return {"items": items, "meshes": [self.mesh(o) for o in items], "views": views}

    def write(self, out: Path, split: str, position: int, unit: Unit, data: dict, counts: dict) -> None:
        folder = out / split / unit.name
        for sub in ("rgb", "depth", "mask", "mask_visib"):
            (folder / sub).mkdir(parents=True)
        cams, gts, infos = {}, {}, {}
        for im, view in enumerate(data["views"]):
            K, w2c, depth = view["K"], view["w2c"], view["depth"]
            units = np.rint(depth.astype(np.float64) * 1000 / DEPTH_SCALE)
            too_far = units > np.iinfo(np.uint16).max
            counts["depth_pixels_beyond_range"] = counts.get("depth_pixels_beyond_range", 0) + int(too_far.sum())
            depth_png = np.where(too_far, 0, units).astype(np.uint16)
            write_png(folder / "rgb" / f"{im:06d}.png", view["rgb"])
            write_png(folder / "depth" / f"{im:06d}.png", depth_png)
            cams[str(im)] = {"cam_K": K.ravel().tolist(), "depth_scale": DEPTH_SCALE,
                             "cam_R_w2c": w2c[:3, :3].ravel().tolist(), "cam_t_w2c": (w2c[:3, 3] * 1000).tolist()}
            gts[str(im)], infos[str(im)] = [], []
            for k, (obj, (vertices, faces, _)) in enumerate(zip(data["items"], data["meshes"])):
                m2c = w2c @ np.asarray(obj["pose"], float)
                gts[str(im)].append({"obj_id": self.obj_id(model_key(obj)), "cam_R_m2c": m2c[:3, :3].ravel().tolist(),
                                     "cam_t_m2c": (m2c[:3, 3] * 1000).tolist()})
                visib = view["instance"] == obj["instance_id"]
                info, full = gt_info(*silhouette(vertices, faces, K, m2c, view["size"]), visib, depth_png > 0)
                infos[str(im)].append(info)
                write_png(folder / "mask_visib" / f"{im:06d}_{k:06d}.png", visib.astype(np.uint8) * 255)
                write_png(folder / "mask" / f"{im:06d}_{k:06d}.png", full.astype(np.uint8) * 255)
        for name, table in (("scene_camera", cams), ("scene_gt", gts), ("scene_gt_info", infos)):
            (folder / f"{name}.json").write_text(json.dumps(table, indent=1) + "\n")
        self.used.update((model_key(obj), mesh) for obj, mesh in zip(data["items"], data["meshes"]))

    def finish(self, out: Path, counts: dict) -> None:
        """models/ for the objects of the exported scenes, and obj_ids.json (every id given out so far)."""
        models = out / "models"
        models.mkdir()
        infos: dict[str, dict] = {}
        for key, (vertices, faces, normals) in self.used.items():
            obj_id = self.obj_id(key)
            mm = vertices * 1000
            (models / f"obj_{obj_id:06d}.ply").write_bytes(ply_bytes(mm, faces, normals))
            infos[str(obj_id)] = model_info(mm)
        infos = dict(sorted(infos.items(), key=lambda kv: int(kv[0])))
        (models / "models_info.json").write_text(json.dumps(infos, indent=1) + "\n")
        (out / "obj_ids.json").write_text(json.dumps(dict(sorted(self.ids.items(), key=lambda kv: kv[1])),
                                                     indent=1) + "\n")
        counts["objects"] = len(infos)


def export_bop(root: Path, out: Path, *, catalog=None, obj_ids: Path | None = None,
               split: tuple[float, float, float] = (1.0, 0.0, 0.0), split_seed: int = 0,
               progress=None) -> ExportSummary:
    """obj_ids: an obj_ids.json of an earlier export whose ids are to be kept (new shapes get new ids)."""
    if catalog is None:
        catalog = load_catalog()
    previous = json.loads(Path(obj_ids).read_text()) if obj_ids else {}
    bop = _Bop(catalog, {k: int(v) for k, v in previous.items()})
    return run_export(root, out, "bop", plan=bop.plan, load=bop.load, write=bop.write, finish=bop.finish,
                      split=split, split_seed=split_seed, split_names=SPLITS, progress=progress, readme=README,
                      options={"depth_scale": DEPTH_SCALE, "obj_ids_from": str(obj_ids) if obj_ids else None})


README = """# BOP export (datagen)

BOP 6D object pose format, millimetres throughout. One BOP scene per datagen scene, `{split}_pbr/{scene:06d}/`
(scene id = datagen scene index; splits by scene with a fixed seed, `export.json`); one image per datagen
view, im_id = the view's position in scene.json `views` (left=0, right=1; view0..view5 = 0..5; cam0 = 0).
Only objects with role "item" are annotated (not the tote, shelf, table or packaging).

- `rgb/{im:06d}.png`: 8-bit sRGB RGB, datagen `{view}/rgb.png` (barriers included).
- `depth/{im:06d}.png`: uint16; depth in mm = value x depth_scale, **depth_scale = 0.1** (0.1 mm steps, at
  most 6.5535 m; farther pixels are 0 and counted in `export.json`). Planar z from datagen `{view}/depth.exr`,
  0 = no hit; the ground-truth surface (behind ignored bands and soft film, at hard plastic).
- `scene_camera.json`: per im_id `cam_K` (3x3 row-major, px, pixel (0,0)'s centre at (0,0)), `depth_scale`,
  `cam_R_w2c` (3x3 row-major) and `cam_t_w2c` (mm): datagen `{view}/camera.json` world_to_camera.
- `scene_gt.json`: per im_id a list, one entry per item (the same order in every image; k below): `obj_id`,
  `cam_R_m2c`, `cam_t_m2c` (mm) = world_to_camera x scene.json `objects[].pose` (model -> world). Every item
  of the scene is listed in every image, visible or not (see visib_fract).
- `scene_gt_info.json`: per entry `bbox_obj` (x, y, w, h of the full silhouette, may extend past the image),
  `bbox_visib`, `px_count_all`, `px_count_valid` (silhouette pixels with depth), `px_count_visib`, `visib_fract`.
- `mask_visib/{im:06d}_{k:06d}.png`: uint8 0/255, the item's visible pixels = datagen `{view}/instance.png` ==
  its instance_id (one ray per pixel centre; through ignored barriers).
- `mask/{im:06d}_{k:06d}.png`: uint8 0/255, the full (unoccluded) silhouette: pixels whose centre falls inside
  a triangle of the model projected with the pose above, united with mask_visib. It approximates BOP's rendered
  masks: analytic spheres are rendered exactly but rasterised here as their mesh, and objects are not clipped
  by anything nearer than 1 mm to the camera plane.
- `models/obj_{id:06d}.ply`: binary PLY, vertices (mm) and normals in the model frame, triangles, from the
  datagen catalog mesh (`catalog.stored(asset_id).parts`, times the object's `scale`) or the primitive's mesh;
  `models/models_info.json`: per obj_id `diameter` (mm), `min_x/y/z`, `size_x/y/z` (mm).
- `obj_ids.json`: shape key -> obj_id. The key is the asset id for catalog meshes at scale 1; primitives,
  whose size is drawn per instance, and rescaled meshes append their dimensions (one BOP object per shape).
  Ids are 1.. in sorted key order; pass an earlier `obj_ids.json` (`--obj-ids`) to keep its ids.
No dataset-level `camera.json` is written: K is per image in scene_camera.json.
"""
