"""Light and film records -> Mitsuba dicts: environments (constant, HDRI, procedural sky / studio), sphere
lights, ceiling panels, emission spectra and the camera's spectral response. Needs an active variant.

In spectral variants a black body or an illuminant is handed to Mitsuba as its tabulated spectrum; RGB variants
cannot carry a spectrum, so they get the spectrum's linear sRGB (the same colour a CIE film records), and a
camera response falls back to CIE (backend.activate says so once per process).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from datagen.materials import spectra
from datagen.materials.textures import environment_image
from datagen.recipe.resources import resolve
from datagen.render.cie import cie_xyz
from datagen.render.objects import MESH
from datagen.spec.models import EmissionSpec, EnvironmentSpec, PanelLightSpec, RenderSpec


def is_spectral() -> bool:
    import mitsuba as mi

    return "spectral" in mi.variant()


def emission_dict(emission: EmissionSpec) -> dict:
    """The radiance of an emitter as a Mitsuba spectrum or RGB dict."""
    if emission.spectrum == "rgb":
        return {"type": "rgb", "value": [emission.radiance * c for c in emission.color]}
    values = spectra.normalised(spectra.spd(emission.spectrum, emission.temperature_k), emission.radiance, cie_xyz())
    if is_spectral():
        return spectra.mitsuba_spectrum(values)
    return {"type": "rgb", "value": [float(max(c, 0.0)) for c in spectra.linear_srgb(values, cie_xyz())]}


def environment_dict(env: EnvironmentSpec) -> dict | None:
    """The environment emitter, or None when its radiance is 0 (Mitsuba refuses an emitter with no energy)."""
    if env.radiance <= 0:
        return None
    # Mitsuba's envmap has +y up; our world is z up
    to_world = [["rotate", [0, 0, 1], env.rotation_deg], ["rotate", [1, 0, 0], 90]]
    # the radiance goes into the pixels: Mitsuba compiles `scale` into the render kernel as a constant, so a
    # radiance drawn per scene would compile a kernel per scene
    if env.type == "hdri":
        pixels = hdri_pixels(str(resolve(env.path).resolve()), env.peak) * np.float32(env.radiance)
        return {"type": "envmap", "bitmap": pixels, "to_world": to_world}
    if env.type in ("sky", "studio"):
        pixels = environment_image(env.type, env.params, env.seed) * np.float32(env.radiance)
        return {"type": "envmap", "bitmap": pixels, "to_world": to_world}
    return {"type": "constant", "radiance": {"type": "rgb", "value": [env.radiance] * 3}}


@lru_cache(maxsize=8)
def hdri_pixels(path: str, peak: float | None = None) -> np.ndarray:
    """An HDRI's linear RGB pixels, read once per worker (read-only: callers scale a copy); with `peak`, pixels
    brighter than peak x the mean luminance (solid-angle weighted) scaled down to it, colour kept."""
    import mitsuba as mi

    pixels = np.array(mi.Bitmap(path).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32, srgb_gamma=False))
    if peak is not None:
        lum = pixels @ spectra.SRGB_LUMINANCE.astype(np.float32)
        rows = np.sin((np.arange(len(pixels)) + 0.5) / len(pixels) * np.pi)[:, None]   # equirect solid angle
        limit = np.float32(peak * (lum * rows).sum() / (rows.sum() * lum.shape[1]))
        pixels = pixels * np.minimum(1.0, limit / np.maximum(lum, 1e-12))[..., None].astype(np.float32)
    pixels.setflags(write=False)
    return pixels


def panel_dict(panel: PanelLightSpec, name: str) -> dict:
    """A ceiling panel as a two-triangle mesh facing down (objects.py makes it an mi.Mesh). A mesh, not
    Mitsuba's `rectangle`: a rectangle's frame and area become constants of the render kernel, so panels drawn
    per scene would compile a kernel per scene; a mesh's vertices are data."""
    c, s = np.cos(np.radians(panel.yaw_deg)), np.sin(np.radians(panel.yaw_deg))
    t = np.radians(panel.tilt_deg)
    half_x, half_y = panel.size[0] / 2, panel.size[1] / 2
    # local frame: x along the panel, y across it tilted by t about x, the face looking down (-z) tilted alike
    across = np.array([0.0, np.cos(t), np.sin(t)])
    face = np.array([0.0, np.sin(t), -np.cos(t)])
    yaw = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    along, across, face = yaw @ np.array([1.0, 0.0, 0.0]), yaw @ across, yaw @ face
    centre = np.asarray(panel.center, dtype=np.float64)
    corners = [centre + sx * half_x * along + sy * half_y * across for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    # winding so that the geometric normal is `face` (Mitsuba's area emitter emits on the normal's side)
    faces = np.array([[0, 2, 1], [0, 3, 2]], dtype=np.uint32)
    return {"type": MESH, "name": name, "bsdf": {"type": "diffuse"},
            "emitter": {"type": "area", "radiance": emission_dict(panel.emission)},
            "vertex_positions": np.ascontiguousarray(corners, dtype=np.float32),
            "vertex_normals": np.ascontiguousarray([face] * 4, dtype=np.float32), "faces": faces}


def pixel_filter(render: RenderSpec) -> dict:
    """A box filter for images the denoiser gets: each sample lands in one pixel, so neighbours' noise stays
    independent (Mitsuba's default gaussian spreads a sample over 4x4 pixels and OIDN keeps the blobs as detail).
    Mitsuba's default otherwise."""
    return {"rfilter": {"type": "box"}} if render.denoise == "oidn" else {}


def film_dict(render: RenderSpec, width: int, height: int) -> dict:
    """hdrfilm (CIE -> sRGB), or a specfilm with the sensor's red, green and blue sensitivities."""
    if render.camera_response == "cie" or not is_spectral():
        return {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgb", **pixel_filter(render)}
    bands = spectra.camera_bands(render.camera_response)
    # specfilm develops its bands in name order
    film = {"type": "specfilm", "width": width, "height": height, **pixel_filter(render)}
    for k, channel in enumerate(("red", "green", "blue")):
        film[f"band{k + 1}_{channel}"] = spectra.mitsuba_spectrum(np.maximum(bands[channel], 0.0))
    return film
