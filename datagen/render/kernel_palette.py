"""One render kernel per recipe, compiled once instead of once per scene.

Dr.Jit compiles a scene's path tracer into a single kernel that holds, as functions, the code of every BSDF,
shape, emitter and sensor object alive in the process, one function per distinct code. A BSDF's code depends on its type tree
(twosided > normalmap > diffuse > bitmap), its bitmaps' sizes and the few parameters Mitsuba keeps as plain
numbers. datagen keeps those numbers out of the code (textures.py draws uv scales into the pixels, emitters.py
draws an environment's radiance into its pixels, materials.py puts every measured metal on one wavelength grid),
so what still varies from scene to scene is which type trees a scene happens to draw: 0.8-1.1 s of LLVM
compile in a 3-4 s tote render.

`hold(recipe, catalog)` keeps alive, for the life of the worker, one BSDF of every type tree the recipe's
materials can draw and one shape of every kind datagen makes. Every scene of the recipe then gets the same
kernel, which Dr.Jit also keeps in its disk cache for the next worker. The palette is a superset: a type tree
it lacks costs a compile, never a wrong image (`missing` lists them, and a test checks recipes have none).
"""
from __future__ import annotations

import itertools
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from datagen.assets import Catalog, Part
from datagen.assets.storage import read_entry
from datagen.materials.floor_textures import concrete_material
from datagen.materials.looks import ASSET, CLASS_PRESETS, TEXTURE, diffuse
from datagen.materials.pod_looks import pod_forms
from datagen.recipe.families import COLOUR_KEY, DIELECTRICS, EXT_IOR, FamilyCfg, VariantCfg, values_of
from datagen.recipe.models import Recipe
from datagen.render.materials import to_mitsuba
from datagen.render.objects import is_asset_texture, to_objects
from datagen.render.scene_dict import mesh_dict
from datagen.spec.models import BumpSpec, MaterialSpec, TextureSpec

log = logging.getLogger(__name__)
GREY = [0.5, 0.5, 0.5]
SHAPE_DEFAULT = {"type": "diffuse"}    # what Mitsuba gives a shape without a BSDF (the lights)


@dataclass(frozen=True)
class Look:
    """What an "asset" colour reads on one part: its base colour, its vertex colours, or a texture file."""

    vertex_colours: bool = False
    texture: Path | None = None

    def part(self) -> Part | None:
        if not self.vertex_colours:
            return None
        return Part("look", np.zeros((3, 3)), np.array([[0, 1, 2]]), colors=np.zeros((3, 3)))


def pool_looks(recipe: Recipe, catalog: Catalog) -> tuple[Look, ...]:
    """The asset looks of a recipe's item pool: base colour, vertex colours if any part has them, and one texture
    file per texture size (the size is in the kernel; the pixels are not). Reads entries, not meshes."""
    looks = {Look()}
    sizes: dict[tuple, Path] = {}
    for asset_id in catalog.resolve_pool(recipe.objects.pool):
        item = catalog.item(asset_id)
        if item.folder is None:
            continue
        if item.materialise is not None:
            item.materialise()
        for part in read_entry(item.folder).parts:
            if part.vertex_colors:
                looks.add(Look(vertex_colours=True))
            if part.texture is not None and part.texture_size is not None:
                sizes.setdefault(tuple(part.texture_size), item.folder / "textures" / part.texture)
    return tuple(sorted(looks, key=str)) + tuple(Look(texture=p) for _, p in sorted(sizes.items()))


def _middle(param):
    names, numeric = values_of(param)
    return names[0] if names else (numeric[0] + numeric[1]) / 2


def variant_forms(family: FamilyCfg, name: str, cfg: VariantCfg, looks: tuple[Look, ...]
                  ) -> Iterator[tuple[MaterialSpec, Look]]:
    """One material of every type tree a family variant can draw: each named choice of its parameters (a
    metal's name is data, not code), each colour source, with and without tint, haze and bump."""
    choices = {k: values_of(v)[0] for k, v in cfg.params.items() if k != "material" and values_of(v)[0]}
    fixed = {k: _middle(v) for k, v in cfg.params.items() if k not in choices}
    colours: list = [None]
    if cfg.colour is not None:
        colours = [GREY]     # textureless scenes make every colour a plain one
        if cfg.colour.procedural > 0:
            colours.append(TEXTURE)
        if cfg.colour.asset > 0:
            colours.append(ASSET)
    tints = [None] + ([GREY] if cfg.tint is not None and cfg.tint.probability > 0 else [])
    hazes = [None] + ([_middle(cfg.haze)] if cfg.haze is not None else [])
    bumps = [None] + ([BumpSpec(seed=0, resolution=cfg.bump.resolution, uv_scale=1.0, tilt_deg=5.0,
                                params={"frequency": 4.0})] if cfg.bump.probability > 0 else [])
    texture = TextureSpec(kind="checks", seed=0, resolution=cfg.texture.resolution, uv_scale=1.0,
                          params={"colours": [GREY, GREY], "frequency": 2.0})
    for picked in itertools.product(*choices.values()):
        for colour, tint, haze, bump in itertools.product(colours, tints, hazes, bumps):
            bsdf = {"type": cfg.bsdf, **fixed, **dict(zip(choices, picked))}
            if cfg.bsdf in DIELECTRICS:
                bsdf["ext_ior"] = EXT_IOR
            if colour is not None:
                bsdf[COLOUR_KEY[cfg.bsdf]] = colour
            if tint is not None:
                bsdf["specular_transmittance"] = tint
            haze_alpha = None if haze is None else _middle(cfg.haze_alpha) if cfg.haze_alpha is not None else 0.1
            material = MaterialSpec(family=family.name, variant=name, material_class=family.class_id, bsdf=bsdf,
                                    texture=texture if colour == TEXTURE else None, bump=bump, haze=haze,
                                    haze_alpha=haze_alpha)
            for look in (looks if colour == ASSET else (Look(),)):
                yield material, look


def _builtin_forms(looks: tuple[Look, ...]) -> Iterator[tuple[MaterialSpec, Look]]:
    """Looks no family draws: plain colours (floors, totes), the "asset" family, fixed-class parts, pods."""
    yield diffuse(GREY), Look()
    for bsdf_type, key in (("diffuse", "reflectance"), ("roughplastic", "diffuse_reflectance")):
        extra = {"alpha": 0.1, "int_ior": 1.49} if bsdf_type == "roughplastic" else {}
        for colour in (GREY, ASSET):
            material = MaterialSpec(family=ASSET, material_class=1, bsdf={"type": bsdf_type, key: colour, **extra})
            for look in (looks if colour == ASSET else (Look(),)):
                yield material, look
    for material_class, bsdf in CLASS_PRESETS.items():
        yield MaterialSpec(family=ASSET, material_class=material_class, bsdf=dict(bsdf)), Look()
    for material in pod_forms():      # shelf bins, frames and labels (materials/pod_looks.py)
        yield material, Look()


def _floor_forms(recipe: Recipe) -> Iterator[tuple[MaterialSpec, Look]]:
    """A concrete floor's look, only for a recipe that has one: its 1024-pixel tile costs ~0.8 s to draw."""
    if recipe.floor.look == "concrete":
        yield concrete_material(GREY, np.random.default_rng(0), recipe.floor.half_extent), Look()


def forms(recipe: Recipe, catalog: Catalog) -> list[dict]:
    """Mitsuba BSDF dicts, one per type tree the recipe can draw (duplicates dropped by signature)."""
    looks = pool_looks(recipe, catalog)
    drawn = itertools.chain(_builtin_forms(looks), _floor_forms(recipe), *(
        variant_forms(family, name, cfg, looks)
        for family in recipe.material_families.values() for name, cfg in family.variants.items()))
    unique: dict[str, dict] = {signature(SHAPE_DEFAULT): SHAPE_DEFAULT}
    for material, look in drawn:
        bsdf = to_mitsuba(material, look.part(), look.texture)
        unique.setdefault(signature(bsdf), bsdf)
    return list(unique.values())


def signature(node) -> str:
    """A BSDF dict's type tree: plugin types, names and bitmap sizes, with every number left out."""
    import mitsuba as mi

    if is_asset_texture(node):     # an asset's image, loaded once per process (objects.asset_texture)
        return f"texture{tuple(mi.traverse(to_objects(node))['data'].shape)}"
    if isinstance(node, dict):
        return "{" + ",".join(f"{k}:{signature(v)}" for k, v in sorted(node.items())) + "}"
    if isinstance(node, np.ndarray):     # a bitmap's pixels, H x W (x C)
        return f"bitmap{node.shape[1]}x{node.shape[0]}x{node.shape[2] if node.ndim == 3 else 1}"
    if isinstance(node, (str, bool)):
        return str(node)
    if isinstance(node, (list, tuple)) and node and isinstance(node[0], (list, tuple)):
        return f"spectrum{len(node)}"
    return "#"


def _shapes(bsdf: dict):
    """A scene with one shape of every kind datagen makes: meshes with and without uv and vertex colours (made
    as scenes make theirs, so their code matches), a sphere and a rectangle. A shape's code is in the kernel
    like a BSDF's."""
    import mitsuba as mi

    scene = {"type": "scene", "sphere": {"type": "sphere", "bsdf": bsdf}, "rectangle": {"type": "rectangle", "bsdf": bsdf}}
    triangle = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    for k, (uv, colours) in enumerate(itertools.product((False, True), repeat=2)):
        part = Part("palette", triangle, np.array([[0, 1, 2]]), normals=np.tile([0.0, 0.0, 1.0], (3, 1)),
                    uv=triangle[:, :2] if uv else None, colors=np.full((3, 3), 0.5) if colours else None)
        scene[f"mesh_{k}"] = mesh_dict(f"palette_{k}", part, np.eye(4), bsdf)
    return mi.load_dict(to_objects(scene))


# built on first use, kept for the life of the process
_SIGNATURES: dict[str, tuple[str, ...]] = {}      # recipe digest -> its palette's signatures
_PALETTES: dict[tuple, tuple] = {}                # (variant, signatures) -> the palette's objects: recipes that
                                                  # differ only in size or spp share one
_ID_CEILINGS: dict[str, tuple] = {}               # variant -> the objects that pin the id tables


def hold(recipe: Recipe, catalog: Catalog) -> tuple:
    """The recipe's palette for the active variant, built on first use and kept for the life of the process
    (nothing on scalar variants, which compile nothing). Cheap after the first call."""
    import mitsuba as mi

    variant = mi.variant()
    if variant.startswith("scalar"):
        return ()
    digest = recipe.digest()
    bsdfs = None
    if digest not in _SIGNATURES:
        bsdfs = forms(recipe, catalog)
        _SIGNATURES[digest] = tuple(signature(b) for b in bsdfs)
    key = (variant, _SIGNATURES[digest])
    if key not in _PALETTES:
        bsdfs = bsdfs or forms(recipe, catalog)
        _PALETTES[key] = tuple(_loaded(bsdfs)) + (_shapes(bsdfs[0]),)
        if variant not in _ID_CEILINGS:    # after the first palette: the ids below it are what later objects get
            _ID_CEILINGS[variant] = _id_ceiling()
    return _PALETTES[key]


def _loaded(bsdfs: list[dict]) -> Iterator:
    """The BSDFs Mitsuba accepts: a form it refuses (roughplastic cannot take vertex colours, whose mean it
    needs) can be in no scene either."""
    import mitsuba as mi

    for bsdf in bsdfs:
        try:
            yield mi.load_dict(to_objects(bsdf))
        except RuntimeError as e:
            log.debug("kernel palette: Mitsuba refuses %s: %s", signature(bsdf), e)


ID_HEADROOM = 1024   # objects of a kind (shapes, BSDFs, emitters, sensors) alive at once that keep the kernel


def _id_ceiling() -> tuple:
    """Fix the kernel's instance-table sizes. Dr.Jit sizes each call's table by the highest id alive among the
    objects of that kind, and those sizes are constants of the kernel: so a scene with one more shape would get
    a new kernel. Making ID_HEADROOM objects of each kind and keeping only the last pins the highest id; the freed
    ids below it are what the scenes' own objects then get."""
    import mitsuba as mi

    kinds = ({"type": "sphere"}, {"type": "diffuse"}, {"type": "constant"}, {"type": "perspective"})
    made = [[mi.load_dict(kind) for _ in range(ID_HEADROOM)] for kind in kinds]
    return tuple(objects[-1] for objects in made)


def missing(recipe: Recipe, catalog: Catalog, bsdfs: list[dict]) -> list[str]:
    """Signatures of BSDF dicts (a scene's) that the recipe's palette lacks: each would cost a compile."""
    have = {signature(b) for b in forms(recipe, catalog)}
    return sorted({signature(b) for b in bsdfs} - have)
