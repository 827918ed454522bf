"""The shelf layout: compartments (a procedural grid of bins, or the cells of a shelf model such as the Kiva pod),
items packed into each one for physics to settle, elastic bands across their openings, and the camera in front.

World frame: the shelf stands on the floor (z = 0) with its face in the plane y = 0; compartments open towards
-y, where the camera stands looking +y."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from datagen.assets import Catalog
from datagen.geometry.cameras import look_at, roll
from datagen.geometry.sdf import read_sdf, shelf_cells
from datagen.geometry.transforms import quat_to_matrix, random_quaternion, rigid, rot_z
from datagen.layouts.base import Layout, register
from datagen.layouts.cameras import single_or_stereo
from datagen.layouts.crops import shelf_crops
from datagen.layouts.items import half_extents, item_material, item_shape, item_volume, pick
from datagen.materials.looks import diffuse
from datagen.recipe.models import BinsCfg, Recipe, RecipeError
from datagen.spec.models import BarrierSpec, CameraSpec, ContainerSpec, MaterialSpec, ObjectSpec, Primitive, matrix

GAP = 0.004                 # m between packed items, and between items and walls, when they are dropped
REF_THICKNESS = 0.001       # m of band at which a tinted band transmits exactly its sampled tint
UPRIGHT_TILT_DEG = 10.0     # standing items start tilted by up to this, so some end up leaning
YAW_JITTER_DEG = 10.0       # items start turned off the shelf's axes by up to this
LYING_TILT_DEG = 6.0        # and tipped by up to this, so they settle against each other
FRAME_GAP = 0.006           # m between the bins and the frame around them
FRAME_POST = 0.04           # m: posts and top beam
PLINTH_RECESS = 0.03        # m the plinth stands back from the shelf face


@dataclass(frozen=True)
class Cell:
    lo: np.ndarray          # world, axis-aligned free space of one compartment; opening at lo[1]
    hi: np.ndarray
    object_id: int          # the object whose walls enclose it


def _scenery(instance_id: int, asset_id: str, semantic_id: int, pose: np.ndarray, material: MaterialSpec,
             primitive: Primitive) -> ObjectSpec:
    return ObjectSpec(instance_id=instance_id, asset_id=asset_id, category="shelf", role="container",
                      semantic_id=semantic_id, material_class=material.material_class, pose=matrix(pose),
                      material=material, primitive=primitive)


def _wall_material(recipe: Recipe, families: dict[str, float], rng: np.random.Generator) -> MaterialSpec:
    return item_material(recipe, pick(families, rng), np.random.default_rng(int(rng.integers(2**63 - 1))), False, 1)


def bin_boxes(lo: np.ndarray, hi: np.ndarray, t: float) -> list[tuple[tuple, tuple]]:
    """(centre, half) of the floor, top, sides and back of a compartment with free space lo..hi, open at lo[1]."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    xc, yc, zc = (x0 + x1) / 2, (y0 + y1 + t) / 2, (z0 + z1) / 2
    wide, deep, tall = (x1 - x0) / 2 + t, (y1 - y0 + t) / 2, (z1 - z0) / 2
    return [((xc, yc, z0 - t / 2), (wide, deep, t / 2)), ((xc, yc, z1 + t / 2), (wide, deep, t / 2)),
            ((x0 - t / 2, yc, zc), (t / 2, deep, tall)), ((x1 + t / 2, yc, zc), (t / 2, deep, tall)),
            ((xc, y1 + t / 2, zc), ((x1 - x0) / 2, t / 2, tall))]


def procedural_shelf(recipe: Recipe, catalog: Catalog, layout: np.random.Generator, mats: np.random.Generator,
                     first_id: int) -> tuple[list[ObjectSpec], list[Cell]]:
    """A grid of open-front bins (bays across x, rows up z) as one object, and a frame (posts, top, a recessed
    plinth, a back panel) as another, set FRAME_GAP apart so no surface of one runs flush into the other."""
    cfg: BinsCfg = recipe.shelf.bins
    semantic = catalog.semantic_id("shelf")
    kind = pick(cfg.kinds, layout)
    bays, rows = int(cfg.bays.sample(layout)), int(cfg.rows.sample(layout))
    widths = [float(cfg.width.sample(layout)) for _ in range(bays)]
    heights = [float(cfg.height.sample(layout)) for _ in range(rows)]
    depth = float(cfg.depth.sample(layout))
    base = float(cfg.base_height.sample(layout))
    t = float((cfg.fabric_wall if kind == "fabric" else cfg.hard_wall).sample(layout))
    walls = _wall_material(recipe, cfg.fabric_materials if kind == "fabric" else cfg.hard_materials, mats)
    frame = diffuse(cfg.frame_color.sample(mats))

    total_w = sum(w + 2 * t for w in widths)
    total_h = sum(h + 2 * t for h in heights)
    boxes, lows = [], []
    z = base
    for h in heights:
        x = -total_w / 2
        for w in widths:
            lo, hi = np.array([x + t, 0.0, z + t]), np.array([x + t + w, depth, z + t + h])
            boxes += bin_boxes(lo, hi, t)
            lows.append((lo, hi))
            x += w + 2 * t
        z += h + 2 * t
    shelf = _scenery(first_id, "shelf_bins", semantic, np.eye(4), walls, Primitive(type="boxes", boxes=tuple(boxes)))
    cells = [Cell(lo, hi, first_id) for lo, hi in lows]

    g, post, outer_d, top = FRAME_GAP, FRAME_POST, depth + t, base + total_h
    half_w = total_w / 2 + g + post
    frame_boxes = (   # (centre, half)
        ((-(total_w / 2 + g + post / 2), outer_d / 2, top / 2), (post / 2, outer_d / 2, top / 2)),
        ((total_w / 2 + g + post / 2, outer_d / 2, top / 2), (post / 2, outer_d / 2, top / 2)),
        ((0.0, outer_d / 2, top + g + post / 2), (half_w, outer_d / 2, post / 2)),
        ((0.0, outer_d / 2 + PLINTH_RECESS / 2, (base - g) / 2), (total_w / 2, (outer_d - PLINTH_RECESS) / 2, (base - g) / 2)),
        ((0.0, outer_d + g + 0.01, (top + g + post) / 2), (half_w, 0.01, (top + g + post) / 2)),
    )
    frame_boxes = tuple(b for b in frame_boxes if min(b[1]) > 0)
    frame_obj = _scenery(first_id + 1, "shelf_frame", semantic, np.eye(4), frame,
                         Primitive(type="boxes", boxes=frame_boxes))
    return [shelf, frame_obj], cells


def model_shelf(recipe: Recipe, catalog: Catalog, mats: np.random.Generator, first_id: int):
    """A static shelf model (SDF): its boxes collide, its mesh renders, its compartments come from its boards."""
    model = read_sdf(recipe.shelf.model)
    lo = np.min([np.asarray(b.centre) - b.half for b in model.boxes], axis=0)
    offset = np.array([0.0, -lo[1], 0.0])          # its face on y = 0, standing where the model stands
    material = _wall_material(recipe, recipe.shelf.bins.hard_materials, mats)
    pod = _scenery(first_id, "shelf_model", catalog.semantic_id("shelf"), rigid(None, offset), material,
                   Primitive(type="sdf", path=recipe.shelf.model))
    cells = [Cell(np.asarray(c.lo) + offset, np.asarray(c.hi) + offset, first_id) for c in shelf_cells(model, "-y")]
    if not cells:
        raise ValueError(f"{recipe.shelf.model}: no compartment found on the shelf model's -y face")
    return [pod], cells


def _rotation(upright: bool, rng: np.random.Generator) -> np.ndarray:
    """Standing as made (tilted a little, so some lean on their neighbours), or lying on one of its faces, turned
    about z and tipped a little: stocked goods rest on a face, not at random angles."""
    # faces to the front, back or sides, a little off square (boxed stock is shelved square)
    yaw = float(rng.choice([0.0, 0.5, 1.0, 1.5])) * math.pi + math.radians(YAW_JITTER_DEG) * rng.uniform(-1, 1)
    if upright:
        tilt = math.radians(UPRIGHT_TILT_DEG) * rng.uniform(-1, 1)
        c, s = math.cos(tilt), math.sin(tilt)
        return rot_z(yaw) @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    face = _FACE_DOWN[int(rng.integers(len(_FACE_DOWN)))]
    return rot_z(yaw) @ _small_tip(rng) @ face


def _small_tip(rng: np.random.Generator) -> np.ndarray:
    tilt = math.radians(LYING_TILT_DEG) * rng.uniform(-1, 1)
    c, s = math.cos(tilt), math.sin(tilt)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


# the six ways a box can lie: which of its axes points up
_FACE_DOWN = (np.eye(3), np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]), np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
              np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]]), np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]]),
              np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]]))


@dataclass
class _Packer:
    """Rows of items across the compartment (x), rows from the front backwards (y), layers up (z): each item's
    rotated bounding box goes where the last one ended, so no two start overlapping."""

    lo: np.ndarray
    hi: np.ndarray
    front: float            # y of the first row's front faces
    reserve: float = 0.0    # depth kept free at the back (so the rows may later move back by this much)
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    row: float = 0.0        # depth of the current row
    top: float = 0.0        # highest top so far: the next layer's floor

    def __post_init__(self):
        self.x, self.y, self.z, self.top = self.lo[0] + GAP, self.front, self.lo[2] + GAP, self.lo[2] + GAP

    def place(self, extent: np.ndarray, spacing: float) -> np.ndarray | None:
        """The centre of a box of `extent` at the next free spot, or None when the compartment is full."""
        if (extent > self.hi - self.lo - 2 * GAP).any():
            return None
        if self.x + extent[0] > self.hi[0] - GAP:                 # the row is full: start one behind it
            self.x, self.y, self.row = self.lo[0] + GAP, self.y + self.row + GAP, 0.0
        if self.y + extent[1] > self.hi[1] - GAP - self.reserve:  # the floor is full: start a layer on top
            self.x, self.y, self.z, self.row = self.lo[0] + GAP, self.front, self.top + GAP, 0.0
        if self.z + extent[2] > self.hi[2] - GAP:
            return None
        spot = np.array([self.x, self.y, self.z]) + extent / 2
        self.x += extent[0] + spacing
        self.row, self.top = max(self.row, extent[1]), max(self.top, self.z + extent[2])
        return spot


def fill_cell(recipe: Recipe, catalog: Catalog, cell: Cell, container_id: int, layout: np.random.Generator,
              mats: np.random.Generator, first_id: int) -> tuple[list[ObjectSpec], float, float]:
    """Items packed as stock is: rows across the compartment from the front backwards, then a layer on top, until
    their summed footprints reach the drawn fill of the floor (above 1: stacked). Each item is, with the
    compartment's drawn repeat probability, the same product as the one before it (same asset, scale and
    material), else a new draw from the pool. In a share of compartments (front_probability) the first row's
    fronts reach the bands' plane, so those items touch the bands from behind. Each item starts GAP clear of what
    it rests on, for physics to drop. Returns the items, their volume share of the compartment and how far back
    (m, +y) they may be moved as one: in a bin whose front row reaches the bands' plane, the distance back to
    the opening (for a bin that then gets no bands: _moved_back), else 0."""
    cfg = recipe.shelf
    pool = catalog.resolve_pool(recipe.objects.pool)
    lo, hi = cell.lo, cell.hi
    width, depth, height = hi - lo
    target = 0.0 if layout.uniform() < cfg.empty_probability else float(cfg.fill.sample(layout)) * width * depth
    repeat = float(cfg.repeat.sample(layout))
    band_plane = min(lo[1], 0.0) - cfg.bands.front_gap           # where cell_bands stretches the bands
    at_bands = layout.uniform() < cfg.front_probability
    back_off = lo[1] + GAP - band_plane if at_bands else 0.0
    packer = _Packer(lo, hi, band_plane if at_bands else lo[1] + GAP, reserve=back_off)
    covered, volume = 0.0, 0.0
    items: list[ObjectSpec] = []
    last = None                                                 # (asset_id, scale, prim, centre, stored, material)
    for _ in range(3 * cfg.max_items):
        if covered >= target or len(items) >= cfg.max_items:
            break
        if last is not None and layout.uniform() < repeat:
            asset_id, scale, prim, centre, stored, material = last
        else:
            asset_id = pool[int(layout.integers(len(pool)))]
            scale, prim, centre, _, stored = item_shape(catalog, asset_id, float(recipe.objects.size.sample(layout)),
                                                        float(recipe.objects.scale.sample(layout)), layout)
            has_look = stored is not None and any(r.texture or r.vertex_colors for r in stored.entry.parts)
            item_rng = np.random.default_rng(int(mats.integers(0, 2**63 - 1)))
            material = item_material(recipe, pick(recipe.objects.materials, mats), item_rng, has_look,
                                     stored.entry.default_material_class if stored else 1)
        rotation = _rotation(layout.uniform() < cfg.upright_probability, layout)
        extent = 2 * np.abs(rotation) @ half_extents(prim, stored, scale)     # world AABB of the rotated box
        spot = packer.place(extent, GAP + layout.uniform(0, 0.08) * extent[0])
        if spot is None:
            last = None                                         # this product does not fit: try another
            continue
        last = (asset_id, scale, prim, centre, stored, material)
        covered += extent[0] * extent[1]
        item = catalog.item(asset_id)
        items.append(ObjectSpec(instance_id=first_id + len(items), asset_id=asset_id, category=item.category,
                                semantic_id=catalog.semantic_id(item.category), material_class=material.material_class,
                                scale=scale, asset_key=stored.entry.import_key if stored else None,
                                pose=matrix(rigid(rotation, spot - rotation @ centre)), material=material,
                                primitive=prim, container_id=container_id))
        volume += item_volume(prim, stored, scale)
    return items, volume / float(width * depth * height), back_off


def _moved_back(items: list[ObjectSpec], dy: float) -> list[ObjectSpec]:
    """Items moved back (+y) together: a bin stocked up to the bands' plane that got no band, so nothing holds
    its front row out there; physics closes such an opening at the shelf face."""
    moved = []
    for item in items:
        pose = np.asarray(item.pose).copy()
        pose[1, 3] += dy
        moved.append(item.model_copy(update={"pose": matrix(pose)}))
    return moved


def band_material(recipe: Recipe, thickness: float, rng: np.random.Generator) -> MaterialSpec:
    """A soft-plastic band material; a tint is the transmittance of REF_THICKNESS of band (Beer-Lambert)."""
    material = item_material(recipe, pick(recipe.shelf.bands.materials, rng), rng, False, 4)
    tint = material.bsdf.get("specular_transmittance")
    if isinstance(tint, list):
        bsdf = dict(material.bsdf, specular_transmittance=[float(c) ** (thickness / REF_THICKNESS) for c in tint])
        material = material.model_copy(update={"bsdf": bsdf})
    return material


def cell_bands(recipe: Recipe, catalog: Catalog, cell: Cell, container_id: int, layout: np.random.Generator,
               mats: np.random.Generator, first_id: int) -> list[BarrierSpec]:
    """Bands stretched across the cell's opening, in front of it, at random heights; anchored at its sides."""
    cfg = recipe.shelf.bands
    bands = []
    for _ in range(int(cfg.count.sample(layout))):
        width, thickness = float(cfg.width.sample(layout)), float(cfg.thickness.sample(layout))
        sag, bow, twist = float(cfg.sag.sample(layout)), float(cfg.bow.sample(layout)), float(cfg.twist_deg.sample(layout))
        low, high = cell.lo[2] + width / 2 + sag + 0.005, cell.hi[2] - width / 2 - 0.005
        if high <= low:
            continue
        z, y = layout.uniform(low, high), min(cell.lo[1], 0.0) - cfg.front_gap   # before the shelf face (y = 0)
        material = band_material(recipe, thickness, np.random.default_rng(int(mats.integers(0, 2**63 - 1))))
        bands.append(BarrierSpec(
            instance_id=first_id + len(bands), kind="elastic_band", ignored=True, container_id=container_id,
            semantic_id=catalog.semantic_id("elastic_band"), material_class=material.material_class, material=material,
            params={"start": [float(cell.lo[0]), float(y), float(z)], "end": [float(cell.hi[0]), float(y), float(z)],
                    "width": width, "thickness": thickness, "sag": sag, "bow": bow, "twist_deg": twist}))
    return bands


def shelf_cameras(recipe: Recipe, cells: list[Cell], rng: np.random.Generator) -> tuple[CameraSpec, ...]:
    """The camera (or stereo pair) in front of a random compartment, looking into the shelf."""
    view = recipe.shelf.view
    cell = cells[int(rng.integers(len(cells)))]
    target = np.array([(cell.lo[0] + cell.hi[0]) / 2, 0.0, (cell.lo[2] + cell.hi[2]) / 2])
    target = target + np.asarray(view.target_jitter.sample(rng))
    eye = target + np.array([0.0, -float(view.distance.sample(rng)), 0.0]) + np.asarray(view.eye_jitter.sample(rng))
    w2c = roll(look_at(eye, target, up=(0.0, 0.0, 1.0)), float(view.roll_deg.sample(rng)))
    return single_or_stereo(recipe.camera, rng, w2c)


def check_model(recipe: Recipe, where: str) -> None:
    """A shelf recipe's static SDF model reads (recipe/models.py checks that the file exists)."""
    if recipe.shelf.model != "procedural":
        try:
            read_sdf(recipe.shelf.model)
        except (OSError, ValueError) as e:
            raise RecipeError(f"{where}: shelf.model: {e}") from None


@register("shelf", paired=True, check=check_model)
def sample_shelf(recipe: Recipe, catalog: Catalog, layout: np.random.Generator, mats: np.random.Generator,
                 cams: np.random.Generator) -> Layout:
    if recipe.shelf.model == "procedural":
        scenery, cells = procedural_shelf(recipe, catalog, layout, mats, first_id=1)
    else:
        scenery, cells = model_shelf(recipe, catalog, mats, first_id=1)
    objects, containers = list(scenery), []
    next_id = len(scenery) + 1
    stocked = []
    for k, cell in enumerate(cells):
        items, occupancy, back_off = fill_cell(recipe, catalog, cell, k + 1, layout, mats, next_id)
        stocked.append((items, back_off))
        next_id += len(items)
        containers.append(ContainerSpec(container_id=k + 1, object_id=cell.object_id, lo=tuple(map(float, cell.lo)),
                                        hi=tuple(map(float, cell.hi)), occupancy=occupancy))
    barriers = []
    for k, cell in enumerate(cells):
        bands = cell_bands(recipe, catalog, cell, k + 1, layout, mats, next_id)
        barriers += bands
        next_id += len(bands)
        items, back_off = stocked[k]
        objects += _moved_back(items, back_off) if back_off and not bands else items
    cameras = shelf_cameras(recipe, cells, cams)
    crop = recipe.shelf.crops
    crops = shelf_crops(cameras[0], tuple(containers), tuple(objects), tuple(barriers), crop.margin, crop.min_size,
                        crop.min_visible)
    return Layout(objects=tuple(objects), cameras=cameras, containers=tuple(containers), barriers=tuple(barriers),
                  crops=crops)
