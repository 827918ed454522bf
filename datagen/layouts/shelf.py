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
from datagen.assets.primitives import BOX_UV_METRES
from datagen.geometry.band_drape import drape_bands
from datagen.layouts.bands import cell_bands
from datagen.layouts.items import half_extents, item_material, item_shape, item_volume, pick
from datagen.materials.pod_looks import bin_surface, frame_material, label_material
from datagen.recipe.models import BinsCfg, Recipe, RecipeError
from datagen.spec.models import CameraSpec, ContainerSpec, MaterialSpec, ObjectSpec, Primitive, matrix

GAP = 0.004                 # m between packed items, and between items and walls, when they are dropped
UPRIGHT_TILT_DEG = 10.0     # standing items start tilted by up to this, so some end up leaning
YAW_JITTER_DEG = 10.0       # items start turned off the shelf's axes by up to this
LYING_TILT_DEG = 6.0        # and tipped by up to this, so they settle against each other
FRAME_GAP = 0.006           # m between the bins and the frame around them
FRAME_POST = 0.04           # m: posts and top beam
PLINTH_RECESS = 0.03        # m the plinth stands back from the shelf face
LABEL_THICKNESS = 0.0005    # m of label stock stuck on a lip
LABEL_FILL = 0.75           # share of the lip's height a label covers, at most
LABEL_MAX_HEIGHT = 0.035    # m


@dataclass(frozen=True)
class Cell:
    lo: np.ndarray          # world, axis-aligned free space of one compartment; opening at lo[1]
    hi: np.ndarray
    object_id: int          # the object whose walls enclose it
    front: float = 0.0      # world y of the most forward scenery surface at the opening (its lip and label)
    lip: bool = False       # a raised lip stands across the opening: items stay behind it, off the bands' plane


def _scenery(instance_id: int, asset_id: str, semantic_id: int, pose: np.ndarray, material: MaterialSpec,
             primitive: Primitive) -> ObjectSpec:
    return ObjectSpec(instance_id=instance_id, asset_id=asset_id, category="shelf", role="container",
                      semantic_id=semantic_id, material_class=material.material_class, pose=matrix(pose),
                      material=material, primitive=primitive)


def _child(rng: np.random.Generator) -> np.random.Generator:
    return np.random.default_rng(int(rng.integers(2**63 - 1)))


def bin_boxes(lo: np.ndarray, hi: np.ndarray, t: float, lip: float = 0.0) -> list[tuple[tuple, tuple]]:
    """(centre, half) of the floor, top, sides and back of a compartment with free space lo..hi, open at lo[1], and
    of its front lip (`lip` m above the floor, t thick, in front of the opening plane) when lip > 0."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    xc, yc, zc = (x0 + x1) / 2, (y0 + y1 + t) / 2, (z0 + z1) / 2
    wide, deep, tall = (x1 - x0) / 2 + t, (y1 - y0 + t) / 2, (z1 - z0) / 2
    boxes = [((xc, yc, z0 - t / 2), (wide, deep, t / 2)), ((xc, yc, z1 + t / 2), (wide, deep, t / 2)),
             ((x0 - t / 2, yc, zc), (t / 2, deep, tall)), ((x1 + t / 2, yc, zc), (t / 2, deep, tall)),
             ((xc, y1 + t / 2, zc), ((x1 - x0) / 2, t / 2, tall))]
    if lip > 0:
        boxes.append(((xc, y0 - t / 2, z0 + (lip - t) / 2), (wide, t / 2, (lip + t) / 2)))
    return boxes


def bin_label(instance_id: int, semantic: int, x: float, front: float, z_lo: float, z_hi: float,
              width: float, rng: np.random.Generator) -> ObjectSpec:
    """A label stuck on a lip's front face (y = front) between z_lo and z_hi, centred at x: a thin box whose front
    face reads its box-projected uv as u across, v = 0..height/width up (the label texture fills that band)."""
    height = min(LABEL_FILL * (z_hi - z_lo), LABEL_MAX_HEIGHT)
    width = min(width, 4 * height)
    centre = np.array([x, front - LABEL_THICKNESS / 2, (z_lo + z_hi) / 2])
    material = label_material(height / width, rng)
    return _scenery(instance_id, "bin_label", semantic, rigid(None, centre), material,
                    Primitive(type="box", size=(width, LABEL_THICKNESS, height)))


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
    lip = float(cfg.lip_height.sample(layout)) if kind == "fabric" else 0.0      # a hard shelf's lip: its board
    walls, _ = bin_surface(kind, BOX_UV_METRES, _child(mats), float(cfg.wear.sample(mats)), float(cfg.stains.sample(mats)))
    frame = frame_material(cfg.frame_kinds, _child(mats))

    total_w = sum(w + 2 * t for w in widths)
    total_h = sum(h + 2 * t for h in heights)
    boxes, lows = [], []
    z = base
    for h in heights:
        x = -total_w / 2
        for w in widths:
            lo, hi = np.array([x + t, 0.0, z + t]), np.array([x + t + w, depth, z + t + h])
            boxes += bin_boxes(lo, hi, t, lip)
            lows.append((lo, hi))
            x += w + 2 * t
        z += h + 2 * t
    shelf = _scenery(first_id, "shelf_bins", semantic, np.eye(4), walls, Primitive(type="boxes", boxes=tuple(boxes)))
    lip_front = -t if lip > 0 else 0.0
    labels = [bin_label(first_id + 2 + k, semantic, (lo[0] + hi[0]) / 2, lip_front, lo[2] - t, lo[2] + lip,
                        float(cfg.label_width.sample(layout)), _child(mats)) for k, (lo, hi) in enumerate(lows)]
    cells = [Cell(lo, hi, first_id, lip_front - LABEL_THICKNESS, lip > 0) for lo, hi in lows]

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
    return [shelf, frame_obj, *labels], cells


def _board_under(model, vertices: np.ndarray, lo: np.ndarray, x: float, width: float) -> tuple[float, float, float]:
    """(front y, z bottom, z top) of the board a model compartment stands on, at its front: the collision box
    whose top meets the compartment's floor, and in front of it any rendered mesh near the label's place (the
    pod's rendered boards reach past their boxes in places)."""
    under = [b for b in model.boxes if abs(b.centre[2] + b.half[2] - lo[2]) < 0.004
             and b.centre[0] - b.half[0] <= x <= b.centre[0] + b.half[0]]
    if not under:
        return float(lo[1]), float(lo[2] - 0.02), float(lo[2])
    z_lo = max(b.centre[2] - b.half[2] for b in under)
    front = min(b.centre[1] - b.half[1] for b in under)
    near = (np.abs(vertices[:, 0] - x) < width) & (vertices[:, 2] > z_lo - 0.005) & (vertices[:, 2] < lo[2] + 0.005) \
        & (vertices[:, 1] < front + 0.02)
    if near.any():
        front = min(front, float(vertices[near, 1].min()))
    return float(front), float(z_lo), float(lo[2])


def model_shelf(recipe: Recipe, catalog: Catalog, layout: np.random.Generator, mats: np.random.Generator,
                first_id: int):
    """A static shelf model (SDF): its boxes collide, its mesh renders in a pod look (the bins' palette colour,
    fabric or laminate), its compartments come from its boards, and each gets a label on its board's front."""
    cfg = recipe.shelf.bins
    model = read_sdf(recipe.shelf.model)
    lo = np.min([np.asarray(b.centre) - b.half for b in model.boxes], axis=0)
    offset = np.array([0.0, -lo[1], 0.0])          # its face on y = 0, standing where the model stands
    kind = pick(cfg.kinds, layout)
    material, _ = bin_surface(kind, BOX_UV_METRES, _child(mats), float(cfg.wear.sample(mats)),
                              float(cfg.stains.sample(mats)))
    semantic = catalog.semantic_id("shelf")
    pod = _scenery(first_id, "shelf_model", semantic, rigid(None, offset), material,
                   Primitive(type="sdf", path=recipe.shelf.model))
    vertices = np.vstack([p.vertices for p in model.parts])
    objects, cells = [pod], []
    for c in shelf_cells(model, "-y"):
        clo, chi = np.asarray(c.lo), np.asarray(c.hi)
        x, width = float(clo[0] + chi[0]) / 2, float(cfg.label_width.sample(layout))
        front, z_lo, z_hi = _board_under(model, vertices, clo, x, width)
        label = bin_label(first_id + 1 + len(cells), semantic, x, front + offset[1], z_lo, z_hi, width, _child(mats))
        objects.append(label)
        cells.append(Cell(clo + offset, chi + offset, first_id, min(front + offset[1], float(clo[1] + offset[1]))
                          - LABEL_THICKNESS))
    if not cells:
        raise ValueError(f"{recipe.shelf.model}: no compartment found on the shelf model's -y face")
    return objects, cells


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
    band_plane = min(lo[1], 0.0, cell.front) - cfg.bands.front_gap   # where cell_bands stretches the bands
    at_bands = layout.uniform() < cfg.front_probability and not cell.lip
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
        scenery, cells = model_shelf(recipe, catalog, layout, mats, first_id=1)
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
        bands = cell_bands(recipe, catalog, cell.lo, cell.hi, cell.front, k + 1, layout, mats, next_id)
        barriers += bands
        next_id += len(bands)
        items, back_off = stocked[k]
        objects += _moved_back(items, back_off) if back_off and not bands else items
    barriers = drape_bands(barriers, objects, catalog)     # at the items' spawn poses; again once they settle
    cameras = shelf_cameras(recipe, cells, cams)
    crop = recipe.shelf.crops
    crops = shelf_crops(cameras[0], tuple(containers), tuple(objects), tuple(barriers), crop.margin, crop.min_size,
                        crop.min_visible)
    return Layout(objects=tuple(objects), cameras=cameras, containers=tuple(containers), barriers=tuple(barriers),
                  crops=crops)
