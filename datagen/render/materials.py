"""Material records -> Mitsuba BSDF dicts, as plain data (objects.py turns them into Mitsuba's).

The families themselves (parameter ranges, sampling) are in recipe/families.py, materials/families.py and
materials/*.yaml; the built-in looks in materials/looks.py. A colour parameter may be "asset" (the object's own texture, vertex colours or base colour, per part) or "texture" (the
record's procedural texture); a record may carry a bump map and, for soft films, haze.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from datagen.assets import Part
from datagen.materials import spectra
from datagen.materials.floor_textures import CONCRETE, concrete_image
from datagen.materials.looks import ASSET, CLASS_PRESETS, TEXTURE
from datagen.materials.pod_textures import POD_TEXTURE_KINDS, pod_texture
from datagen.materials.textures import height_map, normal_map, srgb_to_linear, texture_image
from datagen.render.bsdfs import plugin_name
from datagen.render.emitters import is_spectral
from datagen.spec.models import BumpSpec, MaterialSpec, TextureSpec

COLOUR_KEYS = ("reflectance", "diffuse_reflectance", "specular_reflectance", "specular_transmittance")


def _appearance(part: Part | None, texture: Path | None):
    """The Mitsuba texture for an "asset" colour on one part (an image file is loaded once per process by
    objects.to_objects)."""
    if texture is not None:
        return {"type": "bitmap", "filename": str(texture), "filter_type": "bilinear"}
    if part is not None and part.colors is not None:
        return {"type": "mesh_attribute", "name": "vertex_color"}
    base = part.base_color if part is not None else (0.7, 0.7, 0.7)
    return {"type": "rgb", "value": [float(x) for x in srgb_to_linear(base)]}


def _bitmap(pixels: np.ndarray, raw: bool) -> dict:
    """A procedural image as a repeating bitmap texture; its uv scale is drawn into the pixels (textures.py)."""
    return {"type": "bitmap", "bitmap": pixels, "raw": raw, "filter_type": "bilinear", "wrap_mode": "repeat"}


def texture_dict(texture: TextureSpec) -> dict:
    # float pixels are linear already; raw=False lets spectral variants upsample them to reflectance spectra
    if texture.kind in POD_TEXTURE_KINDS:   # bins and labels: drawn for metric uv, no tiling (pod_textures.py)
        return _bitmap(pod_texture(texture.kind, texture.params, texture.seed, texture.resolution), raw=False)
    if texture.kind == CONCRETE:            # one metre of floor, repeated by the uv transform (floor_textures.py)
        tiles = texture.uv_scale
        return {**_bitmap(concrete_image(texture.params, texture.seed, texture.resolution), raw=False),
                "to_uv": [["scale", [tiles, tiles, 1.0]]]}
    return _bitmap(texture_image(texture.kind, texture.params, texture.seed, texture.resolution, texture.uv_scale),
                   raw=False)


def bump_dict(bump: BumpSpec, bsdf: dict) -> dict:
    """The bump as a tangent-space normal map (its strength is a tilt angle, independent of the uv layout)."""
    normals = normal_map(height_map(bump.params, bump.seed, bump.resolution, bump.uv_scale), bump.tilt_deg)
    return {"type": "normalmap", "normalmap": _bitmap(normals, raw=True), "bsdf": bsdf}


@lru_cache(maxsize=None)
def _measured_ior(metal: str, component: str) -> tuple[float, ...]:
    """Mitsuba's measured eta or k of a metal, resampled onto spectra.WAVELENGTHS."""
    import mitsuba as mi

    wavelengths, values = mi.spectrum_from_file(mi.file_resolver().resolve(f"data/ior/{metal}.{component}.spd"))
    return tuple(float(x) for x in np.interp(spectra.WAVELENGTHS, wavelengths, values))


def _conductor(bsdf: dict) -> dict:
    """A measured metal as eta and k on spectra.WAVELENGTHS, which every metal shares: Mitsuba's own `material`
    spectra have each metal's wavelength count, a constant of the render kernel (kernel_palette.py). RGB
    variants keep the name (Mitsuba turns it into RGB). Only conductors take a `material`."""
    if "material" not in bsdf or not is_spectral():
        return bsdf
    bsdf = dict(bsdf)
    metal = bsdf.pop("material")
    for component in ("eta", "k"):
        bsdf[component] = spectra.mitsuba_spectrum(np.asarray(_measured_ior(metal, component)))
    return bsdf


def to_mitsuba(material: MaterialSpec, part: Part | None = None, texture: Path | None = None) -> dict:
    """Mitsuba BSDF dict of a material record on one part (colours become RGB spectra, upsampled when spectral;
    smooth dielectrics and hazy blends use datagen's plugins on JIT variants, bsdfs.py)."""
    return _with_plugins(_bsdf_dict(material, part, texture))


def _with_plugins(node):
    if not isinstance(node, dict):
        return node

    return {k: plugin_name(v) if k == "type" else _with_plugins(v) for k, v in node.items()}


def _bsdf_dict(material: MaterialSpec, part: Part | None, texture: Path | None) -> dict:
    if part is not None and part.material_class is not None and part.material_class != material.material_class:
        return dict(CLASS_PRESETS.get(part.material_class, material.bsdf))
    bsdf = _conductor(dict(material.bsdf))
    for key in COLOUR_KEYS:
        if bsdf.get(key) == ASSET:
            bsdf[key] = _appearance(part, texture)
        elif bsdf.get(key) == TEXTURE:
            bsdf[key] = texture_dict(material.texture)
        elif key in bsdf and isinstance(bsdf[key], (list, tuple)):
            bsdf[key] = {"type": "rgb", "value": list(bsdf[key])}
    if material.haze:
        # a film's rough-dielectric lobe, or a glossy plastic's rougher coating (elastic bands: glossy + rough)
        rough = {k: v for k, v in bsdf.items() if k != "type"}
        rough_type = "roughplastic" if bsdf["type"] == "roughplastic" else "roughdielectric"
        rough.update(type=rough_type, distribution="ggx", alpha=material.haze_alpha)
        bsdf = {"type": "blendbsdf", "weight": material.haze, "bsdf_0": bsdf, "bsdf_1": rough}
    if material.bump is not None:
        bsdf = bump_dict(material.bump, bsdf)
    if material.bsdf["type"] in ("dielectric", "roughdielectric", "thindielectric"):
        return bsdf   # glass and films are two-sided by nature
    return {"type": "twosided", "bsdf": bsdf}   # open scans and thin walls are seen from both sides
