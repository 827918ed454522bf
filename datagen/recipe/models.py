"""Recipes (scenes/*.yaml) validated into frozen models; every error names the file, the key and what was expected."""
from __future__ import annotations

import hashlib
import json
import math
from functools import partial
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    AfterValidator,
    BeforeValidator,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from datagen.recipe.distributions import Choice, Constant, Dist, Frozen, Uniform, check_dist, parse_dist
from datagen.recipe.families import FamilyCfg, load_family
from datagen.recipe.resources import HDRI_SUFFIXES, camera_responses, describe, hdri_files, resolve, spectrum_kinds
from datagen.recipe.validation import format_errors, yaml_error



class RecipeError(ValueError):
    """A recipe that cannot be used; the message names file, key and expectation."""


def D(lo: float | None = None, hi: float | None = None, size: int = 1, strict_lo: bool = False):
    """A distribution-valued recipe field whose samples must lie in [lo, hi] (or (lo, hi] with strict_lo)."""
    return Annotated[Dist, BeforeValidator(parse_dist),
                     AfterValidator(partial(check_dist, lo=lo, hi=hi, size=size, strict_lo=strict_lo))]


def whole_numbers(dist: Dist, what: str) -> Dist:
    """A count's distribution must only produce whole numbers."""
    low, high = dist.bounds()
    if isinstance(dist, Uniform) or any(x != math.floor(x) for x in (*low, *high)):
        raise ValueError(f"{what} must be whole numbers: use randint, choice or a constant")
    return dist


class AutoExposureCfg(Frozen):
    """`render.exposure: auto`: one exposure per scene from its rendered images (datagen/render/exposure.py)."""

    key: float = Field(0.3, gt=0, lt=1, description="median luminance of the valid pixels the exposure aims at "
                                                    "(linear, 1 = white)")
    clip_share: float = Field(0.005, ge=0, lt=0.5, description="most pixels that may end at white: the exposure is "
                                                               "lowered until no more than this share clips")


class ToneCfg(Frozen):
    """`render.tone`: how exposed linear radiance becomes the PNG (datagen/scene_dir/tone.py)."""

    curve: Literal["clip", "shoulder"] = Field(
        "clip", description="clip: PNG = sRGB(clip(exposure x linear)); shoulder: linear to `knee`, then highlights "
                            "rolled off to white at `white` (as a camera's ISP or Blender's Filmic)")
    knee: float = Field(0.5, gt=0, lt=1, description="shoulder: display-linear value where the roll-off begins")
    white: float = Field(16.0, gt=1, le=1024, description="shoulder: exposed linear value shown as white")

    @model_validator(mode="before")
    @classmethod
    def _curve_name(cls, v):
        return {"curve": v} if isinstance(v, str) else v


class RenderCfg(Frozen):
    spp: int = Field(64, gt=0)
    max_depth: int = Field(16, ge=1, description="path length; glass needs 12+")
    rr_depth: int = Field(8, ge=1, description="Russian roulette from this path depth on (unbiased; the shelf "
                                             "recipes take 3: docs/rendering.md, Sampler, path depth)")
    exposure: Annotated[float, Field(gt=0)] | Literal["auto"] = Field(
        1.0, description="PNG = sRGB(tone(exposure x linear)); auto: metered per scene (auto_exposure)")
    auto_exposure: AutoExposureCfg = AutoExposureCfg()
    tone: ToneCfg = ToneCfg()
    linear_exr: bool = False
    camera_response: str = Field("cie", description="cie, or a sensor of materials/cameras.yaml")
    depth_back: bool = Field(False, description="write depth_back.exr / object_depth.exr (object thickness per pixel)")
    integrator: Literal["auto", "path", "datagen_path"] = Field(
        "auto", description="auto: datagen_path (light through thin sheets) when the scene has any, else path")
    sampler: Literal["independent", "stratified", "multijitter", "ldsampler"] = Field(
        "multijitter", description="measured best at equal time (README, Integrator)")
    denoise: Literal["oidn", "none"] = Field(
        "oidn", description="oidn: Intel Open Image Denoise with albedo and normal guides, films with a box pixel "
                            "filter (a wider one correlates the noise of neighbouring pixels, which the denoiser "
                            "then keeps as texture); none: the raw path-traced image, Mitsuba's gaussian filter")
    keep_noisy: bool = Field(False, description="denoising: also write the raw images (rgb_noisy.png, ...)")
    guide_spp: int = Field(36, gt=0, description="denoising: samples per pixel of the albedo / normal guide pass "
                                                "(from 36 on they go to the denoiser as noise-free: docs/rendering.md)")
    target_error: float | None = Field(
        None, gt=0, description="adaptive sampling: after `spp` samples everywhere, more passes of `spp` only on the "
                                "16 x 16 tiles whose estimated relMSE (raw image) is above this; none: off")
    max_spp: int | None = Field(None, gt=0, description="adaptive sampling: most samples a pixel gets (default 4 x spp)")
    barrier_spp_factor: int = Field(
        1, ge=1, description="samples where the camera sees a band: this many times spp in the pixels whose first "
                             "surface is an ignored barrier and 8 px around them, spp elsewhere (unbiased; "
                             "render/barrier_samples.py); 1: spp everywhere")
    clamp: float | None = Field(
        None, gt=0, description="biased, off by default: cap each indirect light contribution (after the first "
                                "bounce) at this radiance, removing fireflies at a measured darkening (README)")
    wavelengths: Literal["lamps", "film"] = Field(
        "lamps", description="lamps: each ray's wavelengths drawn half from the lamps' spectra, half from the film's "
                             "density (unbiased; fluorescent lines stop making colour noise and fireflies), where "
                             "datagen's render loop renders: denoised (box-filtered) or adaptive images with the cie "
                             "camera response; film: Mitsuba's own density everywhere")
    light_selection: Literal["visible", "uniform"] = Field(
        "visible", description="visible: shadow rays go to each lamp in proportion to the light it casts on what the "
                               "cameras see, an environment's share divided by 8, each at least a quarter of the "
                               "uniform share (unbiased; render/light_selection.py); uniform: Mitsuba's one in N")

    @field_validator("camera_response")
    @classmethod
    def _known_camera(cls, v):
        known = ("cie", *sorted(camera_responses()))
        if v not in known:
            raise ValueError(f"unknown camera response {v!r}; expected one of {', '.join(known)}")
        return v

    @model_validator(mode="after")
    def _sampling_options(self):
        if self.max_spp is not None and self.target_error is None:
            raise ValueError("max_spp is adaptive sampling's cap: set target_error too")
        if self.max_spp is not None and self.max_spp < self.spp:
            raise ValueError(f"max_spp ({self.max_spp}) is below spp ({self.spp}), the first pass")
        if self.barrier_spp_factor > 1 and self.target_error is not None:
            raise ValueError("barrier_spp_factor and target_error both choose where samples go: set one of them")
        if self.clamp is not None and self.integrator == "path":
            raise ValueError("clamp is datagen_path's (stock path has none): use integrator auto or datagen_path")
        return self


class RigCfg(Frozen):
    """Several cameras looking at the tote's centre: evenly spaced on a horizontal ring, or at given positions."""

    count: int = Field(6, ge=2, le=64, description="ring views (ignored when `positions` is given)")
    radius: D(lo=0, strict_lo=True) = Constant(value=0.45)      # m from the vertical through the target
    height: D(lo=0, strict_lo=True) = Constant(value=0.65)      # m above the floor
    start_deg: D() = Constant(value=0.0)                        # azimuth of view0; the others follow anticlockwise
    jitter: D(size=3) = Constant(value=(0.0, 0.0, 0.0))         # per view position offset (m), drawn per view
    positions: tuple[tuple[float, float, float], ...] | None = Field(None, min_length=2, description=
                                                                     "explicit camera positions (m), instead of a ring")


class StereoCfg(Frozen):
    """A rectified pair (views left, right): the right camera sits `baseline` along the left camera's +x."""

    baseline: D(lo=0, strict_lo=True) = Constant(value=0.075)     # m


class CameraNoiseCfg(Frozen):
    """The colour camera's noise on the clean image (datagen/render/camera_noise.py). Defaults: an industrial
    global-shutter colour camera of the IMX264 / IMX250 kind (about 10 ke- full well, 2-3 e- read noise)."""

    full_well: D(lo=0, strict_lo=True) = Uniform(uniform=(6000.0, 12000.0))     # electrons at white
    read_noise: D(lo=0) = Uniform(uniform=(2.0, 6.0))                          # electrons
    vignetting: D(lo=0, hi=1) = Uniform(uniform=(0.0, 0.3))                    # share of cos^4 falloff
    bayer: bool = Field(True, description="RGGB mosaic, then OpenCV's demosaic")
    sensor_resolution: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] | None = Field(
        None, description="the sensor's pixels (default: camera.resolution as the recipe gives it); a render at "
                          "another resolution bins them (full well x N, read noise x sqrt N, N = sensor pixels per "
                          "rendered pixel), as downscaling the sensor's image would")


def _noise_or_none(value):
    return None if value == "none" else value


class CameraCfg(Frozen):
    resolution: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] = (256, 256)
    fov_deg: float = Field(55.0, gt=0, lt=180, description="horizontal field of view")
    height: D(lo=0, strict_lo=True) = Constant(value=0.85)
    xy_jitter: D(size=2) = Constant(value=(0.0, 0.0))
    target_jitter: D(size=3) = Constant(value=(0.0, 0.0, 0.0))
    rig: RigCfg | None = Field(None, description="a multi-view rig (views view0..); replaces the single cam0")
    stereo: StereoCfg | None = Field(None, description="a stereo pair (views left, right) instead of cam0")
    sensor_noise: Annotated[CameraNoiseCfg | None, BeforeValidator(_noise_or_none)] = Field(
        CameraNoiseCfg(), description="the colour camera's shot and read noise on the clean image; none: off")

    @model_validator(mode="after")
    def _one_kind(self):
        if self.rig is not None and self.stereo is not None:
            raise ValueError("choose a multi-view rig or a stereo pair, not both")
        return self

    @model_validator(mode="after")
    def _sensor_is_the_recipes_camera(self):
        """The sensor has the recipe's own resolution unless it says otherwise; a later --resolution override
        (with_overrides) changes what is rendered, not the sensor, so its noise is binned."""
        noise = self.sensor_noise
        if noise is not None and noise.sensor_resolution is None:
            object.__setattr__(self, "sensor_noise", noise.model_copy(update={"sensor_resolution": self.resolution}))
        return self


class ToteCfg(Frozen):
    inner_size: D(lo=0, strict_lo=True, size=3) = Constant(value=(0.4, 0.3, 0.15))
    wall_thickness: D(lo=0, strict_lo=True) = Constant(value=0.01)
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.2, 0.3, 0.5))
    yaw_deg: D() = Constant(value=0.0)
    probability: float = Field(1.0, ge=0, le=1, description="share of scenes that have a tote (else items land on the floor)")


class FloorCfg(Frozen):
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.3, 0.3, 0.3))
    half_extent: float = Field(5.0, gt=0)
    look: Literal["plain", "concrete"] = Field(
        "plain", description="plain: one flat colour; concrete: mottle, aggregate grain and stains around `color` "
                             "(materials/floor_textures.py)")


class ObjectsCfg(Frozen):
    count: D(lo=1) = Constant(value=5.0)
    pool: tuple[str, ...] = Field(min_length=1, description="asset ids, 'category:NAME', 'tag:NAME', 'origin:bundled|library|primitive' or '*'")
    size: D(lo=0, strict_lo=True) = Constant(value=0.08)     # largest extent of analytic primitives (m)
    scale: D(lo=0, strict_lo=True) = Constant(value=1.0)     # stored assets: 1 = their true, metric size
    materials: dict[str, float] = Field(default_factory=lambda: {"diffuse": 1.0}, min_length=1, description=
                                        "weights of material families (materials/*.yaml), FAMILY/VARIANT or 'asset'")
    textureless: bool = Field(False, description="no texture or colour on non-transparent items (textureless ToteMVS)")
    drop_gap: float = Field(0.01, ge=0, description="vertical gap between stacked spawn spheres")
    drop_height: float | None = Field(None, gt=0, description="m above the floor of the lowest spawn; default: just above the rim")

    @field_validator("materials")
    @classmethod
    def _weights(cls, v):
        if any(w < 0 for w in v.values()) or sum(v.values()) <= 0:
            raise ValueError("material weights must be >= 0 and not all zero")
        return v

    @field_validator("count")
    @classmethod
    def _integer_count(cls, v):
        return whole_numbers(v, "object count")


def _spectrum(value: Any) -> Any:
    """A light's spectrum: one name or a choice of names among rgb, blackbody and materials/illuminants.yaml."""
    names = value["choice"] if isinstance(value, dict) and "choice" in value else [value]
    known = spectrum_kinds()
    for name in names:
        if name not in known:
            raise ValueError(f"unknown spectrum {name!r}; expected one of {', '.join(known)}")
    return Choice.model_validate(value) if isinstance(value, dict) else value


Spectrum = Annotated[Any, BeforeValidator(_spectrum)]


class EnvironmentCfg(Frozen):
    type: Literal["constant", "hdri", "sky", "studio"] = "constant"
    radiance: D(lo=0) = Constant(value=0.8)
    path: str | None = Field(None, description="hdri: an .hdr/.exr file, a folder of them (one drawn per scene), "
                                               "library:GLOB (your HDRI library, else the bundled set) or bundled:GLOB")
    rotation_deg: D() = Constant(value=0.0)
    peak: float | None = Field(None, gt=0, description="hdri: dim pixels brighter than this multiple of the map's "
                                                      "mean luminance to it (its lamps and windows, when the "
                                                      "recipe's own lights stand for them); none: as recorded")

    @model_validator(mode="after")
    def _path_given(self):
        if self.type == "hdri" and not self.path:
            raise ValueError("an hdri environment needs a path (an .hdr/.exr file or a folder of them)")
        return self


class EmitterCfg(Frozen):
    radiance: D(lo=0, strict_lo=True) = Constant(value=30.0)   # luminance of the emitting surface
    spectrum: Spectrum = "rgb"           # rgb (radiance x color), blackbody, or an illuminant
    temperature_k: D(lo=1000, hi=40000) = Constant(value=6500.0)   # blackbody only
    color: D(lo=0, hi=1, size=3) = Constant(value=(1.0, 1.0, 1.0))  # rgb only


class SphereLightCfg(EmitterCfg):
    radius: D(lo=0, strict_lo=True) = Constant(value=0.05)
    height: D(lo=0, strict_lo=True) = Constant(value=1.2)
    offset_xy: D(size=2) = Constant(value=(0.3, 0.2))


class PanelsCfg(EmitterCfg):
    """Ceiling light panels facing down, centres drawn in [-spread, spread] around the scene's origin."""

    count: D(lo=0) = Constant(value=2.0)
    size: D(lo=0, strict_lo=True, size=2) = Constant(value=(1.2, 0.3))
    height: D(lo=0, strict_lo=True) = Constant(value=2.5)
    spread_xy: D(lo=0, size=2) = Constant(value=(1.0, 1.0))
    yaw_deg: D() = Constant(value=0.0)

    @field_validator("count")
    @classmethod
    def _integer_count(cls, v):
        return whole_numbers(v, "panel count")


class CeilingCfg(EmitterCfg):
    """A warehouse ceiling: rows of identical fixtures facing down on a regular grid. Rows run along x (the
    aisle, parallel to a shelf's face); `center_xy` is where the grid's middle fixture hangs, so a recipe puts
    one row over the aisle in front of its shelf. Grid and fixture drawn once per scene."""

    rows: D(lo=1) = Constant(value=3.0)
    per_row: D(lo=1) = Constant(value=5.0)
    row_spacing: D(lo=0, strict_lo=True) = Constant(value=3.0)     # m between rows (along y)
    spacing: D(lo=0, strict_lo=True) = Constant(value=3.0)         # m between fixtures in a row (along x)
    height: D(lo=0, strict_lo=True) = Constant(value=5.0)          # m, the fixtures' emitting face above z = 0
    size: D(lo=0, strict_lo=True, size=2) = Constant(value=(1.2, 0.3))   # m, along the row x across it
    center_xy: D(size=2) = Constant(value=(0.0, 0.0))
    yaw_deg: D() = Constant(value=0.0)                             # the whole grid about the vertical
    tilt_deg: D(lo=0, hi=80) = Constant(value=0.0)   # aisle optics: fixtures of a row tilt their face this far
                                                     # across the row, alternately to either side

    @field_validator("rows", "per_row")
    @classmethod
    def _integer_count(cls, v):
        return whole_numbers(v, "ceiling fixture count")


class LightingCfg(Frozen):
    environment: EnvironmentCfg = EnvironmentCfg()
    sphere: SphereLightCfg | None = SphereLightCfg()    # no light wanted: `sphere: null`
    panels: PanelsCfg | None = None
    ceiling: CeilingCfg | None = None


class PhysicsCfg(Frozen):
    time_step: float = Field(1 / 240, gt=0, le=0.05)
    max_steps: int = Field(4800, gt=0)
    check_every: int = Field(24, gt=0)
    linear_threshold: float = Field(0.005, gt=0, description="m/s below which a body counts as at rest")
    angular_threshold: float = Field(0.05, gt=0, description="rad/s")
    friction: float = Field(0.6, ge=0)
    # 1e-4 let a 6 cm cylinder roll round a tote for the whole step budget (1 scene in 10 rejected after 20 s)
    rolling_friction: float = Field(1e-3, ge=0, description="rolling and spinning resistance of items (Bullet units: m)")
    containment_tolerance: float = Field(0.005, ge=0, description="m an object may reach past the tote's inner walls")
    require_inside: bool = Field(True, description="reject a scene when an item ends outside its tote")
    scatter_limit: float = Field(0.35, gt=0, description="m from the centre an item's centre may end up when it "
                                                         "need not be in a tote")


class ActiveStereoCfg(Frozen):
    baseline: float = Field(0.05, gt=0, description="m between the IR cameras")
    spp: int = Field(16, gt=0)
    dot_density: float = Field(0.1, gt=0, le=1)
    dot_resolution: int = Field(640, ge=16, le=8192)
    projector_power: float = Field(4.0, gt=0)
    projector_fov_deg: float = Field(70.0, gt=0, lt=180)
    ambient: float = Field(0.03, ge=0)
    block_size: int = Field(5, ge=1, le=11)
    min_depth: float = Field(0.3, gt=0, description="m: nearest depth the matcher searches (sets its disparity range)")


class NoiseCfg(Frozen):
    sigma_per_m2: float = Field(0.0015, ge=0, description="sigma of Gaussian depth noise = this x z^2 (m)")
    edge_dropout: float = Field(0.5, ge=0, le=1)
    edge_px: int = Field(1, ge=0, le=16)
    dropout: float = Field(0.0, ge=0, le=1)


class SensorDepthCfg(Frozen):
    """Sensor-like depth (depth_sensor.exr): active stereo, a noise model on top of it (or on the exact depth)."""

    active_stereo: ActiveStereoCfg | None = None
    noise: NoiseCfg | None = None


def _family_weights(v: dict[str, float]) -> dict[str, float]:
    if any(w < 0 for w in v.values()) or sum(v.values()) <= 0:
        raise ValueError("material weights must be >= 0 and not all zero")
    return v


FamilyWeights = Annotated[dict[str, float], Field(min_length=1), AfterValidator(_family_weights)]


class BinsCfg(Frozen):
    """The procedural shelf: a grid of open-front compartments (bays across, rows up), a back panel and a frame.
    Bins, shelves and frames take their colours from the pod palette (materials/pod_palette.py); `kinds`, `wear`,
    `stains` and `label_width` also dress a shelf model (the Kiva pod)."""

    bays: D(lo=1) = Choice(choice=[2, 3])
    rows: D(lo=1) = Choice(choice=[2, 3])
    width: D(lo=0.05) = Uniform(uniform=(0.22, 0.38))             # m inside, drawn per bay
    height: D(lo=0.05) = Uniform(uniform=(0.17, 0.26))            # m inside, drawn per row
    depth: D(lo=0.05) = Uniform(uniform=(0.28, 0.4))              # m inside, one per shelf
    base_height: D(lo=0) = Uniform(uniform=(0.1, 0.5))            # m from the floor to the lowest compartment
    kinds: dict[Literal["fabric", "hard"], float] = Field(default_factory=lambda: {"fabric": 1.0, "hard": 1.0},
                                                            description="weights of fabric bins and hard shelves")
    fabric_wall: D(lo=0, strict_lo=True) = Uniform(uniform=(0.003, 0.006))
    hard_wall: D(lo=0, strict_lo=True) = Uniform(uniform=(0.012, 0.02))
    lip_height: D(lo=0) = Uniform(uniform=(0.03, 0.06))            # m: a fabric bin's front lip, above its floor
    frame_kinds: dict[Literal["metal", "painted"], float] = Field(
        default_factory=lambda: {"metal": 1.0, "painted": 2.0}, min_length=1,
        description="weights of bare and powder-coated steel frames (colours: materials/pod_palette.py)")
    wear: D(lo=0, hi=1) = Uniform(uniform=(0.05, 0.4))             # share of the bins' surface worn pale
    stains: D(lo=0, hi=1) = Uniform(uniform=(0.0, 0.25))           # share stained darker (about)
    label_width: D(lo=0.02) = Uniform(uniform=(0.06, 0.09))        # m, a bin label across; its height fits the lip

    @field_validator("bays", "rows")
    @classmethod
    def _integer(cls, v):
        return whole_numbers(v, "bays and rows")


class BandsCfg(Frozen):
    """Elastic bands across each compartment's opening, anchored at its sides: translucent or opaque rubber and
    woven straps (layouts/bands.py), stretched at constant volume, draped over the items they would cut."""

    count: D(lo=0) = Choice(choice=[0, 1, 2, 2, 3])
    relaxed_width: D(lo=0, strict_lo=True) = Uniform(uniform=(0.012, 0.04))          # m, before it is stretched
    relaxed_thickness: D(lo=0, strict_lo=True) = Uniform(uniform=(0.0008, 0.003))
    stretch: D(lo=1) = Uniform(uniform=(1.2, 2.2))     # stretched / relaxed length: width and thickness / sqrt
    sag: D(lo=0) = Uniform(uniform=(0.0, 0.012))                 # m the middle hangs down
    bow: D(lo=0) = Uniform(uniform=(0.0, 0.008))                 # m the middle bulges towards the camera
    twist_deg: D() = Uniform(uniform=(-25.0, 25.0))              # cross-section turn at the middle
    front_gap: float = Field(0.006, ge=0, description="m in front of the compartment's opening plane")
    materials: FamilyWeights = Field(default_factory=lambda: {"elastic_translucent": 3.0, "elastic_opaque": 2.0})

    @field_validator("count")
    @classmethod
    def _integer(cls, v):
        return whole_numbers(v, "band count")


class ShelfViewCfg(Frozen):
    """Where the (stereo) camera stands: in front of a random compartment, looking into the shelf (+y)."""

    distance: D(lo=0, strict_lo=True) = Uniform(uniform=(0.75, 1.05))   # m from the shelf face
    eye_jitter: D(size=3) = Uniform(uniform=((-0.08, -0.05, -0.08), (0.08, 0.05, 0.08)))
    target_jitter: D(size=3) = Uniform(uniform=((-0.05, 0.0, -0.05), (0.05, 0.0, 0.05)))
    roll_deg: D() = Uniform(uniform=(-2.0, 2.0))


class CropsCfg(Frozen):
    margin: float = Field(0.1, ge=0, le=1, description="share of the compartment's image size added on each side")
    min_size: int = Field(32, ge=1, description="pixels: smaller crops are not written")
    min_visible: float = Field(0.6, gt=0, le=1, description="share of the grown window that must lie in the image")


class ShelfCfg(Frozen):
    model: str = Field("procedural", description="procedural (bins), or the path of a static SDF shelf model "
                                                  "(e.g. pybullet_data:kiva_shelf/model.sdf, the Kiva pod): its "
                                                  "compartments come from its boxes")
    bins: BinsCfg = BinsCfg()
    fill: D(lo=0, hi=3) = Uniform(uniform=(0.2, 1.2))     # items' summed footprints / compartment floor (> 1 stacks)
    empty_probability: float = Field(0.1, ge=0, le=1, description="share of compartments left empty")
    upright_probability: float = Field(0.4, ge=0, le=1, description="share of items dropped standing (else lying "
                                                                     "on a face)")
    max_items: int = Field(8, ge=1, description="items per compartment at most")
    repeat: D(lo=0, hi=1) = Uniform(uniform=(0.0, 0.6))   # per compartment: chance an item repeats the one before
    front_probability: float = Field(0.5, ge=0, le=1, description="share of compartments whose front row reaches "
                                                                   "the bands' plane (items touch the bands)")
    bands: BandsCfg = BandsCfg()
    view: ShelfViewCfg = ShelfViewCfg()
    crops: CropsCfg = CropsCfg()


class TableCfg(Frozen):
    """The surface items lie on: a table (top and legs) or a conveyor (belt between side rails)."""

    kinds: dict[Literal["table", "conveyor"], float] = Field(default_factory=lambda: {"table": 1.0, "conveyor": 1.0})
    size: D(lo=0.2, size=2) = Uniform(uniform=((0.9, 0.6), (1.4, 0.9)))       # m, table top (x, y)
    height: D(lo=0.1) = Uniform(uniform=(0.7, 0.85))                          # m, top surface above the floor
    conveyor_width: D(lo=0.2) = Uniform(uniform=(0.5, 0.75))                 # m, belt across y
    table_materials: FamilyWeights = Field(default_factory=lambda: {"diffuse": 2.0, "specular": 1.0})
    belt_color: D(lo=0, hi=1, size=3) = Uniform(uniform=((0.02, 0.02, 0.02), (0.12, 0.12, 0.12)))


class SoftWrapCfg(Frozen):
    """Film a few mm off the item: tight shrink wrap, or a loose bag with sealed ends and an optional header."""

    bag_probability: float = Field(0.6, ge=0, le=1, description="share of soft wraps that are bags (else shrink wrap)")
    offset_shrink: D(lo=0.0005) = Uniform(uniform=(0.001, 0.003))           # m off the item's hull
    offset_bag: D(lo=0.0005) = Uniform(uniform=(0.002, 0.006))    # looser bags float their item off the table
    wrinkles: D(lo=0) = Choice(choice=[3, 4, 5, 6, 8])                       # |sin| ridge families
    wrinkle_amplitude_shrink: D(lo=0) = Uniform(uniform=(0.0002, 0.001))     # m per ridge
    wrinkle_amplitude_bag: D(lo=0) = Uniform(uniform=(0.0005, 0.0025))
    wrinkle_frequency: D(lo=0, strict_lo=True) = Uniform(uniform=(8.0, 60.0))    # ridges per metre
    seal_length: D(lo=0) = Uniform(uniform=(0.01, 0.035))                    # m a bag runs past the item's ends
    header_probability: float = Field(0.3, ge=0, le=1, description="share of bags with a header past one seal")
    header_length: D(lo=0) = Uniform(uniform=(0.02, 0.05))
    edge: float = Field(0.006, gt=0.001, description="m, longest triangle edge before displacement")
    materials: FamilyWeights = Field(default_factory=lambda: {"soft_plastic": 1.0})

    @field_validator("wrinkles")
    @classmethod
    def _integer(cls, v):
        return whole_numbers(v, "wrinkle count")


class HardShellCfg(Frozen):
    """A rigid clear shell (rounded box) around the item: a clamshell, or a blister on a printed card."""

    blister_probability: float = Field(0.5, ge=0, le=1, description="share of hard packs on a card backing")
    max_item_size: float = Field(0.2, gt=0, description="m: larger items (cereal boxes) get soft film instead; "
                                                        "clamshells are for small goods")
    margin: D(lo=0.001) = Uniform(uniform=(0.004, 0.012))                    # m between item box and shell outside
    wall: D(lo=0.0002) = Uniform(uniform=(0.0004, 0.001))                    # m wall thickness
    corner_radius: D(lo=0.0005) = Uniform(uniform=(0.004, 0.015))
    card_margin: D(lo=0) = Uniform(uniform=(0.01, 0.03))                     # m of card around the shell
    card_thickness: D(lo=0.0002) = Uniform(uniform=(0.0006, 0.0015))
    materials: FamilyWeights = Field(default_factory=lambda: {"hard_plastic": 1.0})
    card_materials: FamilyWeights = Field(default_factory=lambda: {"diffuse": 1.0})


class PackagingCfg(Frozen):
    types: dict[Literal["soft", "hard", "none"], float] = Field(
        default_factory=lambda: {"soft": 2.0, "hard": 1.0, "none": 0.0},
        description="weights of soft film, hard plastic and unwrapped items (the paper: 2/3 soft, 1/3 hard)")
    soft: SoftWrapCfg = SoftWrapCfg()
    hard: HardShellCfg = HardShellCfg()

    @field_validator("types")
    @classmethod
    def _weights(cls, v):
        return _family_weights(v)


class TableViewCfg(Frozen):
    """The (stereo) camera looking down at the table's centre from a random direction."""

    distance: D(lo=0.1) = Uniform(uniform=(0.45, 0.75))      # m from the target
    elevation_deg: D(lo=10, hi=90) = Uniform(uniform=(45.0, 85.0))
    azimuth_deg: D() = Uniform(uniform=(0.0, 360.0))
    target_jitter: D(size=3) = Uniform(uniform=((-0.04, -0.04, 0.0), (0.04, 0.04, 0.0)))


class TabletopCfg(Frozen):
    table: TableCfg = TableCfg()
    count: D(lo=1) = Choice(choice=[1, 2, 3])
    spread: float = Field(0.18, ge=0, description="m: items start within this of the table's centre")
    packaging: PackagingCfg = PackagingCfg()
    view: TableViewCfg = TableViewCfg()

    @field_validator("count")
    @classmethod
    def _integer(cls, v):
        return whole_numbers(v, "item count")


class Recipe(Frozen):
    name: str
    layout: Literal["tote", "shelf", "tabletop"] = Field(
        "tote", description="tote: items in a tote on the floor; shelf: compartments of a shelf behind elastic "
                            "bands; tabletop: packaged items on a table or conveyor")
    shelf: ShelfCfg = ShelfCfg()
    tabletop: TabletopCfg = TabletopCfg()
    render: RenderCfg = RenderCfg()
    camera: CameraCfg = CameraCfg()
    tote: ToteCfg = ToteCfg()
    floor: FloorCfg = FloorCfg()
    objects: ObjectsCfg
    lighting: LightingCfg = LightingCfg()
    physics: PhysicsCfg = PhysicsCfg()
    sensor_depth: SensorDepthCfg | None = Field(None, description="off by default: exact depth only")
    max_attempts: int = Field(4, ge=1, description="tries per scene, each with a derived sub-seed")
    material_families: dict[str, FamilyCfg] = Field(default_factory=dict, description=
                                                    "families defined in the recipe; others come from materials/")

    def with_overrides(self, *, spp: int | None = None, resolution: tuple[int, int] | None = None) -> "Recipe":
        render = self.render if spp is None else self.render.model_copy(update={"spp": spp})
        camera = self.camera if resolution is None else self.camera.model_copy(update={"resolution": resolution})
        return self.model_copy(update={"render": render, "camera": camera})

    def digest(self) -> str:
        """sha256 of the canonical JSON of the validated recipe (recorded in every scene.json)."""
        text = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


def _material_keys(recipe: Recipe) -> list[tuple[str, str]]:
    """(recipe key, FAMILY[/VARIANT]) of every material choice the recipe makes."""
    keys = [(f"objects.materials.{k}", k) for k in recipe.objects.materials]
    if recipe.layout == "shelf":
        shelf = recipe.shelf
        keys += [(f"shelf.bands.materials.{k}", k) for k in shelf.bands.materials]
    if recipe.layout == "tabletop":
        top = recipe.tabletop
        keys += [(f"tabletop.table.table_materials.{k}", k) for k in top.table.table_materials]
        keys += [(f"tabletop.packaging.soft.materials.{k}", k) for k in top.packaging.soft.materials]
        keys += [(f"tabletop.packaging.hard.materials.{k}", k) for k in top.packaging.hard.materials]
        keys += [(f"tabletop.packaging.hard.card_materials.{k}", k) for k in top.packaging.hard.card_materials]
    return keys


def _with_families(recipe: Recipe, source: str) -> Recipe:
    """The recipe with every family it names, so the recipe hash covers their ranges."""
    families = dict(recipe.material_families)
    for where, key in _material_keys(recipe):
        if key == "asset":
            continue
        name, _, variant = key.partition("/")
        if name not in families:
            try:
                families[name] = load_family(name)
            except ValueError as e:
                raise RecipeError(f"{source}: {where}: {e}") from None
        if variant and variant not in families[name].variants:
            raise RecipeError(f"{source}: {where}: family {name!r} has no variant {variant!r}; "
                              f"variants: {', '.join(sorted(families[name].variants))}")
    return recipe.model_copy(update={"material_families": dict(sorted(families.items()))})


def parse_recipe(data: Any, source: str = "<recipe>") -> Recipe:
    if not isinstance(data, dict):
        raise RecipeError(f"{source}: (top level): expected a mapping of recipe keys, got {type(data).__name__}")
    try:
        recipe = Recipe.model_validate(data)
    except ValidationError as e:
        raise RecipeError(format_errors(source, e, Recipe)) from None
    return _with_families(recipe, source)


def load_recipe(path: str | Path) -> Recipe:
    """Read and validate a recipe file. Resource paths (HDRIs, a shelf model) are kept as written, so scene.json and
    the recipe hash do not depend on where the checkout lives; plain relative paths are resolved against the
    working directory, path forms (`library:*`, `pybullet_data:...`) as datagen.resources says."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise RecipeError(f"{path}: recipe file not found") from None
    except yaml.YAMLError as e:
        raise RecipeError(yaml_error(path, e)) from None
    recipe = parse_recipe(data, str(path))
    model = recipe.shelf.model
    if recipe.layout == "shelf" and model != "procedural":
        if not resolve(model).is_file():
            raise RecipeError(f"{path}: shelf.model: no SDF file at {describe(model)}; expected 'procedural', the "
                              "path of a static SDF shelf model, or pybullet_data:REL (a file of pybullet's own data)")
    env = recipe.lighting.environment
    if env.type == "hdri" and not hdri_files(env.path):
        raise RecipeError(f"{path}: lighting.environment.path: no HDRI at {describe(env.path)}: expected an "
                          f"{'/'.join(HDRI_SUFFIXES)} file, a folder of them, or library:GLOB / bundled:GLOB "
                          "matching at least one")
    return recipe
