"""Denoising (`render.denoise: oidn`): Intel Open Image Denoise on each view's colour, guided by the albedo and
normal of the first non-specular surface (guides.py), rendered for the same scene variant (with or without
barriers), so paired images are denoised the same way and stay pixel-aligned.

The colour films then use a box pixel filter (emitters.pixel_filter): OIDN expects every pixel's noise to be
independent of its neighbours'. Mitsuba's default gaussian filter spreads each sample over 4x4 pixels; OIDN
reads the resulting blobs as texture and keeps them (a 4 spp tote: relMSE 0.19 -> 0.19 with the gaussian,
0.57 -> 0.0085 with the box, against a 256 spp gaussian reference; docs/rendering.md).
"""
from __future__ import annotations

import numpy as np
import pyoidn

from datagen.render.guides import render_guides
from datagen.render.objects import to_objects
from datagen.render.scene_dict import batch_sensor_dict, batchable, sensor_dict
from datagen.spec.models import SceneSpec

QUALITY = "high"
# guides at this many samples per pixel or more go to OIDN as noise-free (cleanAux); below it as noisy (OIDN then
# uses weights trained on noisy guides; it does not filter them first). On the bench's barrier scene clean guides at
# 36 spp lower the denoised relMSE by 1-10 % against the same guides taken as noisy; at 16 spp taking them as clean
# raises it by 15-35 % (guides.py). Prefiltering them with OIDN's own filter first buys nothing on the shelf view
# for 2.9x the filter's time (tools/measure_denoise.py, docs/rendering.md)
CLEAN_GUIDE_SPP = 36
PAD = 16         # pixels mirrored out at each border before denoising


def guides(spec: SceneSpec, scene) -> list[tuple[np.ndarray, np.ndarray]]:
    """(albedo, normal) of every view of `scene`, in view order, through hdrfilm sensors made for the pass (the
    guide integrator's AOVs need an hdrfilm, whatever camera response the colour film develops): one batch
    sensor when the views share a size, as the colour pass does."""
    import mitsuba as mi

    cie = spec.render.model_copy(update={"camera_response": "cie"})
    render = spec.render
    if batchable(spec):
        sensor = mi.load_dict(to_objects(batch_sensor_dict(spec.model_copy(update={"render": cie}))))
        albedo, normal = render_guides(scene, sensor, render.guide_spp, render.seed)
        w = spec.cameras[0].width
        return [(albedo[:, k * w:(k + 1) * w], normal[:, k * w:(k + 1) * w]) for k in range(len(spec.cameras))]
    return [render_guides(scene, mi.load_dict(to_objects(sensor_dict(c, cie))), render.guide_spp, render.seed)
            for c in spec.cameras]


def denoise(color: np.ndarray, albedo: np.ndarray, normal: np.ndarray, guide_spp: int) -> np.ndarray:
    """OIDN's ray-tracing filter on linear HDR colour with albedo and normal guides rendered at `guide_spp`
    (taken as noisy below CLEAN_GUIDE_SPP, as noise-free from it on).

    The images are mirrored out by PAD pixels first and cut back after: at the image's own border OIDN lacks
    context (a flat floor at 16 spp: outermost rows 2-3 % off, single pixels 12 %)."""
    pad = min(PAD, color.shape[0] - 1, color.shape[1] - 1)

    def padded(image):
        mirrored = np.pad(image, ((pad, pad), (pad, pad), (0, 0)), mode="reflect")
        return np.ascontiguousarray(mirrored, dtype=np.float32)

    clean = pyoidn.denoise(padded(color), padded(albedo), padded(normal), hdr=True, quality=QUALITY,
                           clean_aux=guide_spp >= CLEAN_GUIDE_SPP)
    return np.maximum(clean[pad:pad + color.shape[0], pad:pad + color.shape[1]], 0.0)


def denoise_views(spec: SceneSpec, scene, images: list[np.ndarray]) -> list[np.ndarray]:
    """Every view's colour of `scene`, denoised with that scene's own guides."""
    return [denoise(rgb, albedo, normal, spec.render.guide_spp)
            for rgb, (albedo, normal) in zip(images, guides(spec, scene))]
