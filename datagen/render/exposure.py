"""Auto exposure: one exposure per scene, metered from its rendered linear images (numpy only, no Mitsuba).

What is metered: the with-barrier image of every view (the scene as the camera sees it), on its valid pixels
(depth > 0), for the median luminance; every image that will be written with the exposure (with and without
barriers, without packaging, each view) for the highlights. One exposure for all of them keeps stereo views
and with/without-barrier pairs photometrically consistent: they differ only by what the scene differs by.

The exposure aims the median luminance at `key`, then is lowered until at most `clip_share` of the valid
pixels reach white (a glossy band or a lamp's reflection may clip; the shelf may not) and at most
FRAME_CLIP_SHARE of all pixels (lamps and windows of the environment behind the scene). It runs after denoising, on
the images that are written, so a raw image's fireflies do not pull it down, and before the camera's own
noise, which is modelled in exposed units (camera_noise.py), as a camera meters before it captures.
"""
from __future__ import annotations

import numpy as np

from datagen.materials.spectra import SRGB_LUMINANCE
from datagen.scene_dir import tone
from datagen.spec.models import AutoExposureSpec, RenderSpec, SceneSpec, ToneSpec

LUMA = SRGB_LUMINANCE.astype(np.float32)
WHITE = 0.99      # display-linear value at which sRGB rounds to 255 (sRGB(0.9907) = 254.5 / 255)
FRAME_CLIP_SHARE = 0.008   # most of the whole frame that may clip, keeping previews under 1 % with noise


def luminance(rgb: np.ndarray) -> np.ndarray:
    return np.nan_to_num(rgb, nan=0.0, posinf=0.0).astype(np.float32) @ LUMA


def _peaks(img: np.ndarray) -> np.ndarray:
    return np.nan_to_num(img, nan=0.0, posinf=0.0).max(axis=-1)


def meter(aim: AutoExposureSpec, metered: list[np.ndarray], valid: list[np.ndarray],
          written: list[np.ndarray], written_valid: list[np.ndarray],
          curve: ToneSpec = tone.CLIP) -> tuple[float, AutoExposureSpec]:
    """(exposure, the record with what was metered) for images at exposure 1. `metered[k]` is read where
    `valid[k]`; `written` are all the images the exposure will be applied to, `written_valid` their masks;
    `curve` the tone curve they are written with (what reaches white depends on it)."""
    lum = np.concatenate([luminance(img)[mask].ravel() for img, mask in zip(metered, valid)])
    median = float(np.median(lum)) if lum.size else 0.0
    scene = np.concatenate([_peaks(img)[mask].ravel() for img, mask in zip(written, written_valid)])
    frame = np.concatenate([_peaks(img).ravel() for img in written])
    # the scene's surfaces clip at most clip_share; the whole frame (lamps and windows of the environment seen
    # behind the scene included, which a camera clips too) at most FRAME_CLIP_SHARE
    highlight = float(np.quantile(scene, 1.0 - aim.clip_share)) if scene.size else 0.0
    frame_highlight = float(np.quantile(frame, 1.0 - FRAME_CLIP_SHARE))
    # an empty or black image (nothing lit in view) keeps exposure 1: there is nothing to aim at
    # the key is a display value: below the shoulder's knee display and exposed values are equal
    key_exposure = tone.inverse(aim.key, curve) / median if median > 0 else 1.0
    white = tone.inverse(WHITE, curve)
    exposure = min([key_exposure] + [white / h for h in (highlight, frame_highlight) if h > 0])
    record = aim.model_copy(update={"metered_median": median, "metered_highlight": highlight,
                                    "metered_frame_highlight": frame_highlight, "key_exposure": key_exposure})
    return float(exposure), record


def sensor_white(render: RenderSpec) -> float:
    """The exposed value the camera's full well holds (camera_noise.py). A metered scene is exposed to the right:
    its highlight fills the well (at least white, 1; at most the tone curve's white), so a scene of little contrast
    keeps the electrons of a plain exposure and only one whose highlights need the shoulder gets shadows brightened
    after capture, with their shot noise. A fixed exposure has the whole curve's range."""
    aim = render.auto_exposure
    if aim is None or aim.metered_median is None:
        return tone.saturation(render.tone)
    highlight = render.exposure * max(aim.metered_highlight, aim.metered_frame_highlight)
    return float(np.clip(highlight, 1.0, tone.saturation(render.tone)))


def needs_metering(spec: SceneSpec) -> bool:
    """Auto exposure asked for and not yet metered (a re-rendered scene.json keeps its recorded exposure)."""
    aim = spec.render.auto_exposure
    return aim is not None and aim.metered_median is None


def metered_spec(spec: SceneSpec, images: list, valid: list, *passes: list) -> SceneSpec:
    """The spec with its exposure metered from `images` (the with-barrier views) and the other `passes`."""
    pairs = [(img, mask) for views in (images, *passes) for img, mask in zip(views, valid) if img is not None]
    exposure, record = meter(spec.render.auto_exposure, images, valid, [p[0] for p in pairs], [p[1] for p in pairs],
                             spec.render.tone)
    render = spec.render.model_copy(update={"exposure": exposure, "auto_exposure": record})
    return spec.model_copy(update={"render": render})
