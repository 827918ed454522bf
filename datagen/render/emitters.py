"""Light and film records -> Mitsuba dicts: environments (constant, HDRI, procedural sky / studio), sphere
lights, ceiling panels, emission spectra and the camera's spectral response. Needs an active variant.

In spectral variants a black body or an illuminant is handed to Mitsuba as its tabulated spectrum; RGB variants
cannot carry a spectrum, so they get the spectrum's linear sRGB (the same colour a CIE film records), and a
camera response falls back to CIE (backend.activate says so once per process).
"""
from __future__ import annotations

import numpy as np

from datagen.materials import spectra
from datagen.materials.textures import environment_image
from datagen.recipe.resources import resolve
from datagen.render.cie import cie_xyz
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
    if env.type == "hdri":
        return {"type": "envmap", "filename": str(resolve(env.path).resolve()), "scale": env.radiance,
                "to_world": to_world}
    if env.type in ("sky", "studio"):
        # the radiance goes into the pixels: Mitsuba compiles `scale` into the render kernel as a constant
        pixels = environment_image(env.type, env.params, env.seed) * np.float32(env.radiance)
        return {"type": "envmap", "bitmap": pixels, "to_world": to_world}
    return {"type": "constant", "radiance": {"type": "rgb", "value": [env.radiance] * 3}}


def panel_dict(panel: PanelLightSpec) -> dict:
    # a Mitsuba rectangle spans [-1, 1]^2 and faces +z; flip it to face the floor
    to_world = [["translate", list(panel.center)], ["rotate", [0, 0, 1], panel.yaw_deg],
                ["scale", [panel.size[0] / 2, panel.size[1] / 2, 1.0]], ["rotate", [1, 0, 0], 180]]
    return {"type": "rectangle", "to_world": to_world,
            "emitter": {"type": "area", "radiance": emission_dict(panel.emission)}}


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
