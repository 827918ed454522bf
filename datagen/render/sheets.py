"""Bands rendered alone, for compositing over a photograph (`datagen overlay`): what the sheets add (L) and what
they let through (T), per pixel, from two Mitsuba passes of the same band meshes, materials, lights and seed.

Behind the bands stands a backdrop: a camera-facing rectangle at `backdrop_z` (camera z, m) covering the view,
with a black BSDF, so nothing behind the bands reflects light back at them (the photo's content is not in the
scene: inter-reflection between band and items is left out, as are the bands' shadows on the items).

- L pass: the lights and environment, the backdrop emitting nothing. Every pixel's radiance is light the bands
  reflect or scatter towards the camera (Fresnel reflection of the lights and environment, the hazy lobe's
  sheen); 0 off the bands.
- T pass: no lights at all but the backdrop, which emits radiance 1 (RGB white, upsampled to a flat spectrum on
  spectral variants): a pixel then holds exactly the transmittance towards the camera, through the thin and the
  hazy lobe, integrated over the spectrum into RGB by the same film as any render (1 off the bands). Rendering it
  alone rather than as (lights + white) - L keeps the lights' noise out of T.

A hazy band's rough lobe spreads what lies behind it; T holds its energy, `haze_lobe` measures its angular spread
by sampling the BSDF, and the compositor blurs the photo with it (datagen/overlay/composite.py)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen.geometry.barriers import band_part
from datagen.geometry.cameras import mitsuba_to_world, pixel_rays
from datagen.render.emitters import emission_dict, environment_dict, panel_dict
from datagen.render.groundtruth import intersect
from datagen.render.integrator import register
from datagen.render.materials import to_mitsuba
from datagen.render.objects import to_objects
from datagen.render.scene_dict import barrier_key, mesh_dict, sensor_dict
from datagen.spec.models import BarrierSpec, CameraSpec, LightsSpec, MaterialSpec, RenderSpec

BACKDROP = "backdrop"
BACKDROP_MARGIN = 1.5       # the backdrop covers the view's footprint at its depth this many times over


@dataclass(frozen=True)
class SheetPasses:
    light: np.ndarray           # H x W x 3 float32: radiance the bands add (L)
    transmittance: np.ndarray   # H x W x 3 float32: RGB transmittance through the bands (T), 1 off them
    band_z: np.ndarray          # H x W float32: camera z of the first band surface, 0 where no band
    band_id: np.ndarray         # H x W int64: instance id of that band, 0 where none


def _backdrop(camera: CameraSpec, z: float, emitting: bool) -> dict:
    """A rectangle facing the camera at camera depth z, large enough to fill the view."""
    K = np.asarray(camera.K)
    half_w = BACKDROP_MARGIN * z * max(K[0, 2] + 0.5, camera.width - K[0, 2] - 0.5) / K[0, 0]
    half_h = BACKDROP_MARGIN * z * max(K[1, 2] + 0.5, camera.height - K[1, 2] - 0.5) / K[1, 1]
    to_world = mitsuba_to_world(np.asarray(camera.world_to_camera))   # Mitsuba's camera looks down its +z
    # a Mitsuba rectangle faces +z; turned about y it faces -z: back at the camera
    node = {"type": "rectangle", "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.0] * 3}},
            "to_world": [["matrix", to_world.tolist()], ["translate", [0.0, 0.0, z]], ["scale", [half_w, half_h, 1.0]],
                         ["rotate", [0, 1, 0], 180]]}
    if emitting:
        node["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}}
    return node


def sheets_dict(bands: tuple[BarrierSpec, ...], lights: LightsSpec | None, camera: CameraSpec,
                render: RenderSpec) -> dict:
    """The Mitsuba dict of the bands and the lights (None: no lights) seen by one camera, without a backdrop (plain
    data). The bands are datagen's own band meshes (geometry/barriers.py) and BSDFs (render/materials.py)."""
    scene: dict = {"type": "scene", "sensor": sensor_dict(camera, render)}
    for band in bands:
        part = band_part(band.params)
        scene[barrier_key(band.instance_id)] = mesh_dict(barrier_key(band.instance_id), part, np.eye(4),
                                                         to_mitsuba(band.material, part))
    # the thin-barrier path tracer: light reaches the backdrop side through the sheets as in the scene renders
    scene["integrator"] = {"type": register(), "max_depth": render.max_depth, "rr_depth": render.rr_depth}
    if render.clamp:
        scene["integrator"]["clamp"] = render.clamp
    if lights is None:
        return scene
    environment = environment_dict(lights.environment)
    if environment is not None:
        scene["environment"] = environment
    if lights.sphere is not None:
        s = lights.sphere
        scene["light"] = {"type": "sphere", "center": list(s.position), "radius": s.radius,
                          "emitter": {"type": "area", "radiance": emission_dict(s.emission)}}
    for k, panel in enumerate(lights.panels):
        scene[f"light_panel_{k}"] = panel_dict(panel, f"light_panel_{k}")
    return scene


def render_sheets(bands: tuple[BarrierSpec, ...], lights: LightsSpec, camera: CameraSpec, render: RenderSpec,
                  backdrop_z: float) -> SheetPasses:
    """L, T and the bands' first-surface depth and ids for one view (the variant must be active)."""
    import mitsuba as mi

    lit = to_objects(sheets_dict(bands, lights, camera, render))
    # the T pass shares the band meshes (and their BSDFs) of the L pass, only its emitters differ
    dark = {k: v for k, v in lit.items() if k == "type" or k == "sensor" or k == "integrator" or k.startswith("barrier_")}
    passes = []
    for plain, emitting in ((lit, False), (dark, True)):
        scene = mi.load_dict({**plain, BACKDROP: to_objects(_backdrop(camera, backdrop_z, emitting))},
                             optimize=False, parallel=False)
        image = mi.render(scene, sensor=0, spp=render.spp, seed=render.seed)
        passes.append(np.array(image, dtype=np.float32)[..., :3])
    light, through = passes
    band_z, band_id = cast_bands(scene, bands, camera)
    transmittance = np.where(band_id[..., None] > 0, through, 1.0).astype(np.float32)
    return SheetPasses(np.where(band_id[..., None] > 0, light, 0.0).astype(np.float32), transmittance, band_z, band_id)


def cast_bands(scene, bands: tuple[BarrierSpec, ...], camera: CameraSpec) -> tuple[np.ndarray, np.ndarray]:
    """One ray through each pixel centre (as groundtruth.cast): camera z and instance id of the band it hits."""
    K, w2c = np.asarray(camera.K), np.asarray(camera.world_to_camera)
    origin, directions = pixel_rays(K, w2c, camera.width, camera.height)
    hits = intersect(scene, origin, directions)
    ids = {barrier_key(b.instance_id): b.instance_id for b in bands}
    by_shape = np.array([ids.get(s.id(), 0) for s in scene.shapes()] + [0], dtype=np.int64)
    band_id = by_shape[np.where(hits.valid, hits.shape, -1)]
    z = (hits.points - origin) @ w2c[2, :3]
    band_id = np.where(hits.valid & (z > 0), band_id, 0)
    shape = (camera.height, camera.width)
    return np.where(band_id > 0, z, 0.0).astype(np.float32).reshape(shape), band_id.reshape(shape)


HAZE_SAMPLES = 4096
HAZE_WAVELENGTHS = (450.0, 510.0, 570.0, 630.0)    # nm: the lobes' share of the light is nearly grey


@dataclass(frozen=True)
class HazeLobe:
    share: float        # of the light a band transmits, the part through its rough (hazy) lobe
    sigma_rad: float    # angular spread of that lobe's transmitted directions (Gaussian sigma, radians)


def haze_lobe(material: MaterialSpec) -> HazeLobe:
    """The hazy lobe of a band material, measured at normal incidence by sampling Mitsuba's own BSDFs: the mean
    transmitted weight of the thin and the rough lobe (their blend weight applied), and the spread of the rough
    lobe's transmitted directions, as the sigma of a 2-D Gaussian with the same median deviation (robust to the
    GGX tail). A clear material has share 0."""
    if not material.haze:
        return HazeLobe(0.0, 0.0)
    import mitsuba as mi

    blend = to_mitsuba(material)
    while blend.get("type") not in ("blendbsdf", "datagen_blendbsdf"):    # a bump map wraps it
        blend = blend["bsdf"]
    thin, _ = _sample_transmission(mi, mi.load_dict(to_objects(blend["bsdf_0"])))
    rough, deviations = _sample_transmission(mi, mi.load_dict(to_objects(blend["bsdf_1"])))
    w = float(blend["weight"])
    thin, rough = (1 - w) * thin, w * rough
    share = rough / (thin + rough) if thin + rough > 0 else 0.0
    sigma = float(np.median(deviations)) / np.sqrt(2 * np.log(2)) if deviations.size else 0.0
    return HazeLobe(float(share), float(sigma))


def _sample_transmission(mi, bsdf) -> tuple[float, np.ndarray]:
    """(mean transmitted weight, deviation angles of the transmitted samples) of a BSDF lit along its normal:
    HAZE_SAMPLES samples in one vectorised call on JIT variants, one at a time on scalar ones."""
    rng = np.random.default_rng(0)      # a fixed quadrature: the measurement is a property of the material
    u1, u2 = rng.random(HAZE_SAMPLES).astype(np.float32), rng.random((HAZE_SAMPLES, 2)).astype(np.float32)
    scalar = mi.variant().startswith("scalar")
    batches = [(float(u1[k]), mi.Point2f(*u2[k]), 1) for k in range(HAZE_SAMPLES)] if scalar else \
        [(mi.Float(u1), mi.Point2f(*u2.T), HAZE_SAMPLES)]
    wz, weight = [], []
    for sample1, sample2, n in batches:
        bs, w = bsdf.sample(mi.BSDFContext(), _normal_incidence(mi, n), sample1, sample2)
        # a value the samples do not change (a clear sheet's weight) comes back once, not n times
        wz.append(np.broadcast_to(np.array(bs.wo.z, dtype=np.float64).reshape(-1), (n,)))
        channels = np.array(mi.unpolarized_spectrum(w), dtype=np.float64)
        channels = channels.reshape(len(channels), -1) if channels.ndim > 1 else channels.reshape(-1, 1)
        weight.append(np.broadcast_to(channels.mean(axis=0), (n,)))
    wz, weight = np.concatenate(wz), np.concatenate(weight)
    through = wz < 0
    return float(np.mean(np.where(through, weight, 0.0))), np.arccos(np.clip(-wz[through], -1.0, 1.0))


def _normal_incidence(mi, n: int):
    """n surface interactions seen along their normal (+z, the local frame), at HAZE_WAVELENGTHS when spectral."""
    if n == 1:
        si = mi.SurfaceInteraction3f()
    else:
        import drjit as dr

        si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = mi.Vector3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    if "spectral" in mi.variant():
        si.wavelengths = mi.Spectrum(*HAZE_WAVELENGTHS)
    return si
