"""sample(recipe, catalog, seed, index) -> SceneSpec: layout, materials, lights and cameras before physics.

The domain's sampler (tote.py, shelf.py, tabletop.py) is looked up by the recipe's `layout` name (base.py)."""
from __future__ import annotations

import importlib.metadata

from datagen import __version__
from datagen.assets import Catalog
from datagen.layouts.base import domain as layout_domain
from datagen.layouts.items import fixed_class_parts
from datagen.layouts.lighting import sample_lights
from datagen.materials.floor_textures import concrete_material
from datagen.materials.looks import diffuse
from datagen.recipe.models import Recipe
from datagen.spec.models import (MATERIAL_CLASSES, ActiveStereoSpec, AutoExposureSpec, CameraNoiseSpec, FloorSpec,
                                 NoiseSpec, RenderSpec, SceneSpec, SensorSpec, ToneSpec)
from datagen.spec.seeding import render_seed, sensor_seed, stream


def _wavelengths(render) -> str:
    """What the render will do: lamp-drawn wavelengths need datagen's render loop (denoised, adaptive or
    barrier-sampled images) and a CIE film (render/wavelengths.py)."""
    own_loop = render.denoise == "oidn" or render.target_error is not None or render.barrier_spp_factor > 1
    return "lamps" if render.wavelengths == "lamps" and own_loop and render.camera_response == "cie" else "film"


def _max_spp(render) -> int | None:
    """Adaptive sampling's cap: the recipe's, else 4 x spp; None when adaptive sampling is off."""
    if render.target_error is None:
        return None
    return render.max_spp or 4 * render.spp


def _floor_material(recipe: Recipe, mats, rng):
    """The floor's colour from the materials stream (as before there was a concrete look), its texture from its
    own stream, so choosing a look changes nothing else in the scene."""
    colour = recipe.floor.color.sample(mats)
    if recipe.floor.look == "concrete":
        return concrete_material(colour, rng, recipe.floor.half_extent)
    return diffuse(colour)


def _exposure(render) -> dict:
    """A fixed exposure, or auto exposure's aim (metered after rendering; exposure 1 until then)."""
    if render.exposure != "auto":
        return {"exposure": render.exposure}
    aim = AutoExposureSpec(key=render.auto_exposure.key, clip_share=render.auto_exposure.clip_share)
    return {"exposure": 1.0, "auto_exposure": aim}


def _denoiser_version() -> str:
    """The installed OIDN binding's version, recorded in scene.json (pyoidn's 2.5.1.0 is OIDN 2.5.1)."""
    return importlib.metadata.version("pyoidn")


def _camera_noise(recipe: Recipe, dataset_seed: int, index: int, attempt: int) -> CameraNoiseSpec | None:
    cfg = recipe.camera.sensor_noise
    if cfg is None:
        return None
    rng = stream(dataset_seed, index, "camera_noise", attempt)
    # a render smaller than the sensor is its image binned: N sensor pixels summed per rendered pixel
    (sw, sh), (w, h) = cfg.sensor_resolution or recipe.camera.resolution, recipe.camera.resolution
    binning = sw * sh / (w * h)
    # from 2 x 2 binning on, each rendered pixel holds a whole RGGB cell: full colour, no mosaic left to demosaic
    # (a mosaic at the rendered size would put a 5 MP sensor's zipper edges on 100x larger pixels)
    return CameraNoiseSpec(full_well=float(cfg.full_well.sample(rng)) * binning,
                           read_noise=float(cfg.read_noise.sample(rng)) * binning**0.5,
                           vignetting=float(cfg.vignetting.sample(rng)), bayer=cfg.bayer and binning < 4,
                           seed=int(rng.integers(0, 2**31 - 1)), binning=binning)


def _sensor(recipe: Recipe, dataset_seed: int, index: int, attempt: int) -> SensorSpec | None:
    cfg = recipe.sensor_depth
    if cfg is None or (cfg.active_stereo is None and cfg.noise is None):
        return None
    stereo = ActiveStereoSpec(**cfg.active_stereo.model_dump()) if cfg.active_stereo else None
    noise = NoiseSpec(**cfg.noise.model_dump()) if cfg.noise else None
    return SensorSpec(seed=sensor_seed(dataset_seed, index, attempt), active_stereo=stereo, noise=noise)


def dataset_classes(catalog: Catalog) -> dict[str, dict[str, str]]:
    """classes.json of a dataset: semantic ids from the catalog, the fixed material classes."""
    return {"semantic": catalog.semantic_classes(), "material": {str(k): v for k, v in MATERIAL_CLASSES.items()}}


def sample_scene(recipe: Recipe, catalog: Catalog, dataset_seed: int, index: int, attempt: int = 0,
                 recipe_hash: str | None = None) -> SceneSpec:
    layout = stream(dataset_seed, index, "layout", attempt)
    mats = stream(dataset_seed, index, "materials", attempt)
    lighting = stream(dataset_seed, index, "lighting", attempt)
    cams = stream(dataset_seed, index, "cameras", attempt)
    domain = layout_domain(recipe.layout)
    placed = domain.sample(recipe, catalog, layout, mats, cams)
    objects, containers, barriers, cameras, crops = (placed.objects, placed.containers, placed.barriers,
                                                     placed.cameras, placed.crops)
    objects, barriers = fixed_class_parts(tuple(objects), tuple(barriers), catalog)
    floor = FloorSpec(half_extent=recipe.floor.half_extent, semantic_id=catalog.semantic_id("floor"),
                      material=_floor_material(recipe, mats, stream(dataset_seed, index, "floor", attempt)))
    return SceneSpec(
        code_version=__version__, recipe_name=recipe.name, recipe_hash=recipe_hash or recipe.digest(),
        dataset_seed=dataset_seed, scene_index=index, attempt=attempt, views=tuple(c.name for c in cameras),
        render=RenderSpec(spp=recipe.render.spp, max_depth=recipe.render.max_depth,
                          rr_depth=recipe.render.rr_depth, **_exposure(recipe.render),
                          seed=render_seed(dataset_seed, index, attempt), linear_exr=recipe.render.linear_exr,
                          camera_response=recipe.render.camera_response, depth_back=recipe.render.depth_back,
                          integrator=recipe.render.integrator, sampler=recipe.render.sampler,
                          paired=domain.paired, packaging_mask=domain.packaging_mask,
                          denoise=recipe.render.denoise, keep_noisy=recipe.render.keep_noisy,
                          guide_spp=recipe.render.guide_spp, target_error=recipe.render.target_error,
                          max_spp=_max_spp(recipe.render), barrier_spp_factor=recipe.render.barrier_spp_factor,
                          clamp=recipe.render.clamp,
                          wavelengths=_wavelengths(recipe.render),
                          light_selection=recipe.render.light_selection,
                          tone=ToneSpec(**recipe.render.tone.model_dump()),
                          denoiser_version=_denoiser_version() if recipe.render.denoise == "oidn" else None),
        floor=floor, objects=tuple(objects), barriers=tuple(barriers), containers=tuple(containers),
        crops=tuple(crops),
        lights=sample_lights(recipe.lighting, lighting), cameras=cameras,
        classes=dataset_classes(catalog),
        sensor=_sensor(recipe, dataset_seed, index, attempt),
        camera_noise=_camera_noise(recipe, dataset_seed, index, attempt),
    )


def check_recipe(recipe: Recipe, where: str) -> None:
    """The domain's own pre-flight check of the files a recipe names (RecipeError), before any long work."""
    check = layout_domain(recipe.layout).check
    if check is not None:
        check(recipe, where)
