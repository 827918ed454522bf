"""One shot (a photo, or a rectified stereo pair) end to end: place and tint the bands, render them alone, composite
them over the photo, augment when asked, and hand the writer a Sample (datagen's scene directory, written whole
by scene_dir.writer). `overlay_views` is the physical part alone, also used on datagen's own renders to check it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from datagen import __version__
from datagen.assets import Catalog
from datagen.geometry.barriers import band_part
from datagen.geometry.cameras import stereo_right
from datagen.layouts.lighting import sample_lights
from datagen.layouts.scene import dataset_classes
from datagen.layouts.bands import band_material
from datagen.materials.looks import diffuse
from datagen.overlay.augment import augment, draw_augment
from datagen.overlay.composite import blur_sigma, composite
from datagen.overlay.config import OverlayCfg
from datagen.overlay.hsl import draw_hsl, tinted
from datagen.overlay.photos import Intrinsics, Photo, PhotoError, linear
from datagen.overlay.placement import camera_pose, place_band
from datagen.recipe.models import Recipe
from datagen.render.sheets import SheetPasses, haze_lobe, render_sheets
from datagen.spec.models import (BarrierSpec, CameraSpec, FloorSpec, LightsSpec, OverlayRecord, RenderSpec, SceneSpec,
                                 matrix)
from datagen.spec.sample import GroundTruth, Sample, ViewSample
from datagen.spec.seeding import render_seed, stream

BACKDROP_BEYOND = 1.05      # the black / white backdrop stands this much beyond the farthest surface


@dataclass(frozen=True)
class Overlaid:
    rgb: np.ndarray             # H x W x 3 linear radiance (photo / exposure units), bands composited
    passes: SheetPasses
    mask: np.ndarray            # H x W bool: a band is the first surface (pixel-centre ray)
    share: np.ndarray           # H x W: hazy share of the transmitted light
    sigma: np.ndarray           # H x W: blur sigma (pixels) of what lies behind


def band_z_range(bands: tuple[BarrierSpec, ...], camera: CameraSpec) -> float:
    """The farthest camera z of any band vertex."""
    w2c = np.asarray(camera.world_to_camera)
    return max(float(np.max(band_part(b.params).vertices @ w2c[2, :3] + w2c[2, 3])) for b in bands)


def overlay_views(photo: np.ndarray, depth: np.ndarray | None, camera: CameraSpec, bands: tuple[BarrierSpec, ...],
                  lights: LightsSpec, render: RenderSpec, behind: float) -> Overlaid:
    """Bands over one photo (linear RGB in render units, i.e. linear sRGB / exposure), physically: the sheets'
    passes rendered with the photo's camera, the hazy blur sized by the photo's depth (or `behind` m beyond the
    band where there is none)."""
    far = band_z_range(bands, camera) + behind
    if depth is not None and (depth > 0).any():
        far = max(far, float(np.percentile(depth[depth > 0], 99)))
    passes = render_sheets(bands, lights, camera, render, BACKDROP_BEYOND * far)
    band_z = passes.band_z
    mask = passes.band_id > 0
    if depth is not None:       # as groundtruth.first_surface: a surface nearer than the band is the first one
        mask &= (depth == 0) | (band_z < depth)
    lobes = {b.instance_id: haze_lobe(b.material) for b in bands}
    ids = np.array([0] + sorted(lobes), dtype=np.int64)
    lut_share = np.array([0.0] + [lobes[i].share for i in ids[1:]])
    lut_sigma = np.array([0.0] + [lobes[i].sigma_rad for i in ids[1:]])
    index = np.searchsorted(ids, passes.band_id)
    share, sigma_rad = lut_share[index], lut_sigma[index]
    behind_z = np.where(depth > 0, depth, band_z + behind) if depth is not None else band_z + behind
    sigma = blur_sigma(float(np.asarray(camera.K)[0][0]), sigma_rad, band_z, behind_z)
    rgb = composite(photo, passes.transmittance, passes.light, mask, np.where(mask, share, 0.0), sigma)
    return Overlaid(rgb, passes, mask, share, sigma)


def shot_cameras(photos: list[Photo], intr: Intrinsics, height: float) -> tuple[CameraSpec, ...]:
    """cam0 for a single photo; left and right (right at +baseline along the left's x) for a stereo pair."""
    w2c = camera_pose(height)
    width, h = photos[0].size
    if len(photos) == 2:
        if photos[1].size != photos[0].size:
            raise PhotoError(f"{photos[1].path}: {photos[1].size[0]}x{photos[1].size[1]}, its left view "
                             f"{photos[0].path.name} is {width}x{h}; a stereo pair has one size")
        if intr.baseline is None:
            raise PhotoError(f"{photos[0].path}: a stereo pair needs a baseline: give --baseline M or \"baseline\" "
                             "in the intrinsics JSON")
    K = intr.for_size(width, h, photos[0].path)
    fov = float(np.degrees(2 * np.arctan(width / (2 * K[0, 0]))))
    if len(photos) == 1:
        return (CameraSpec(name="cam0", width=width, height=h, fov_x_deg=fov, K=matrix(K), world_to_camera=matrix(w2c)),)
    pair = ("left", "right")
    return tuple(CameraSpec(name=n, width=width, height=h, fov_x_deg=fov, K=matrix(K), world_to_camera=matrix(m),
                            baseline=intr.baseline, stereo_pair=pair)
                 for n, m in zip(pair, (w2c, stereo_right(w2c, intr.baseline))))


def draw_bands(cfg: OverlayCfg, base: Recipe, catalog: Catalog, camera: CameraSpec, depth: np.ndarray | None,
               seed: int, index: int) -> tuple[tuple[BarrierSpec, ...], dict]:
    """The shot's bands (placed with the first view's depth) and their records."""
    layout, mats = stream(seed, index, "layout"), stream(seed, index, "materials")
    bands, records = [], {}
    K = np.asarray(camera.K)
    for k in range(int(cfg.bands.count.sample(layout))):
        placed = place_band(base.shelf.bands, cfg.bands, K, (camera.height, camera.width), depth,
                            cfg.bands.camera_height, layout)
        material_rng = np.random.default_rng(int(mats.integers(0, 2**63 - 1)))
        hsl = draw_hsl(cfg.hsl, material_rng)
        material = tinted(band_material(base, placed.params["thickness"], material_rng), hsl)
        iid = k + 1
        bands.append(BarrierSpec(instance_id=iid, kind="elastic_band", ignored=True,
                                 semantic_id=catalog.semantic_id("elastic_band"), material_class=material.material_class,
                                 material=material, params=placed.params))
        records[str(iid)] = {**placed.record, "hsl": hsl}
    return tuple(bands), records


def overlay_shot(photos: list[Photo], intr: Intrinsics, cfg: OverlayCfg, base: Recipe, catalog: Catalog, seed: int,
                 index: int, recipe_name: str, recipe_hash: str) -> Sample:
    cameras = shot_cameras(photos, intr, cfg.bands.camera_height)
    bands, records = draw_bands(cfg, base, catalog, cameras[0], photos[0].depth, seed, index)
    lights = sample_lights(base.lighting, stream(seed, index, "lighting"))
    # a photo is already exposed: the recipe's fixed exposure converts it to render units; auto exposure meters a
    # rendered scene, and there is none here, so 1 (render units = the photo's linear values)
    exposure = cfg.render.exposure or (1.0 if base.render.exposure == "auto" else base.render.exposure)
    render = RenderSpec(spp=cfg.render.spp or base.render.spp, max_depth=base.render.max_depth,
                        rr_depth=base.render.rr_depth, exposure=exposure,
                        seed=render_seed(seed, index), camera_response=base.render.camera_response,
                        sampler=base.render.sampler, paired=True)
    draw = draw_augment(cfg.augment, stream(seed, index, "augment"))
    views, haze = [], {}
    for photo, camera in zip(photos, cameras):
        done = overlay_views(linear(photo.srgb) / exposure, photo.depth, camera, bands, lights, render, cfg.bands.behind)
        views.append(_view_sample(camera, photo, done, draw, exposure))
    for b in bands:
        lobe = haze_lobe(b.material)
        haze[str(b.instance_id)] = {"share": lobe.share, "sigma_rad": lobe.sigma_rad}
    record = OverlayRecord(photos=tuple(p.path.name for p in photos), photo_sha256=tuple(p.sha256 for p in photos),
                           depth=tuple(None if p.depth_path is None else p.depth_path.name for p in photos),
                           recipe=recipe_name, bands=records, augment=draw, haze=haze)
    spec = SceneSpec(code_version=__version__, recipe_name=cfg.name, recipe_hash=recipe_hash, dataset_seed=seed,
                     scene_index=index, attempt=0, views=tuple(c.name for c in cameras), render=render,
                     floor=FloorSpec(half_extent=0.0, material=diffuse((0.0, 0.0, 0.0))), objects=(),
                     barriers=bands, lights=lights, cameras=cameras, classes=dataset_classes(catalog), overlay=record)
    return Sample(spec, tuple(views))


def _view_sample(camera: CameraSpec, photo: Photo, done: Overlaid, draw: dict, exposure: float) -> ViewSample:
    H, W = camera.height, camera.width
    depth = np.zeros((H, W), np.float32) if photo.depth is None else photo.depth
    mask = done.mask.astype(np.uint8)
    first = np.where(done.mask, done.passes.band_z, depth).astype(np.float32)
    disparity = None
    if camera.baseline is not None:
        with np.errstate(divide="ignore"):
            disparity = np.where(depth > 0, camera.K[0][0] * camera.baseline / depth, 0.0).astype(np.float32)
    gt = GroundTruth(depth=depth, instance=np.zeros((H, W), np.uint16), semantic=np.zeros((H, W), np.uint16),
                     material=np.zeros((H, W), np.uint8), normal=np.zeros((H, W, 3), np.float32), depth_first=first,
                     barrier_mask=mask, disparity=disparity)
    photo_linear = linear(photo.srgb) / exposure
    return ViewSample(camera, augment(done.rgb, draw), gt, rgb_nobarrier=augment(photo_linear, draw),
                      transmittance=np.where(done.mask[..., None], done.passes.transmittance, 1.0).astype(np.float32))

