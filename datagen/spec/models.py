"""SceneSpec: the frozen, JSON-serialisable description of one scene. Every stage is a function of it, and
scene.json is exactly its JSON, so `datagen rerender scene.json` rebuilds the scene from this alone."""
from __future__ import annotations

import json
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, model_serializer, model_validator

Vec3 = tuple[float, float, float]
Matrix3 = tuple[Vec3, Vec3, Vec3]
Matrix4 = tuple[tuple[float, float, float, float], ...]

MATERIAL_CLASSES = {0: "none", 1: "diffuse", 2: "specular", 3: "transparent", 4: "soft_plastic", 5: "hard_plastic"}


class Spec(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


def matrix(a: np.ndarray) -> tuple:
    """A numpy matrix as nested tuples of Python floats (exact JSON round trip)."""
    return tuple(tuple(float(x) for x in row) for row in np.asarray(a, dtype=np.float64))


class TextureSpec(Spec):
    """A procedural texture (datagen/textures.py): rebuilt from kind, parameters and seed."""

    kind: str                   # noise, stripes, checks, label
    seed: int
    resolution: int             # pixels per side
    uv_scale: float             # tiles per unit of uv
    params: dict[str, Any]      # colours (sRGB) and the kind's shape parameters


class BumpSpec(Spec):
    """A bump: a tileable noise height field, shaded as a normal map whose normals tilt by `tilt_deg` (RMS)."""

    seed: int
    resolution: int
    uv_scale: float
    tilt_deg: float
    params: dict[str, Any]      # frequency, roughness


class MaterialSpec(Spec):
    family: str                 # materials/<family>.yaml, or "asset" / "fixed" for built-in looks
    variant: str | None = None  # the family's variant that was drawn
    material_class: int         # 0..5, see MATERIAL_CLASSES
    bsdf: dict[str, Any]        # Mitsuba plugin type and its parameters, JSON values only; a colour is an RGB
                                # list, "asset" (the object's own look) or "texture" (`texture` below)
    texture: TextureSpec | None = None
    bump: BumpSpec | None = None
    haze: float | None = None   # soft films: weight of the rough-dielectric lobe blended in
    haze_alpha: float | None = None


class Primitive(Spec):
    type: Literal["sphere", "box", "cylinder", "tote", "boxes", "sdf"]
    radius: float | None = None             # sphere, cylinder (axis = object z)
    height: float | None = None             # cylinder
    size: Vec3 | None = None                # box: full extents, centred at the object origin
    inner_size: Vec3 | None = None          # tote: inner x, y, z; origin at the centre of the floor's top face
    wall_thickness: float | None = None
    path: str | None = None                 # sdf: a static SDF model (datagen/geometry/sdf.py), as the recipe names it
    boxes: tuple[tuple[Vec3, Vec3], ...] | None = None   # boxes: static scenery as (centre, half extents) boxes


class ObjectSpec(Spec):
    instance_id: int
    asset_id: str
    category: str
    semantic_id: int
    material_class: int
    role: Literal["item", "container", "packaging"] = "item"   # packaging: a solid barrier (hard plastic), its
                                                               # shape in `barriers` under the same instance id
    scale: float = 1.0                      # applied to the catalog mesh before `pose`
    asset_key: str | None = None            # import key of the stored asset used (None: primitive)
    pose: Matrix4                           # mesh coordinates (after scale) -> world
    material: MaterialSpec
    primitive: Primitive | None = None
    container_id: int | None = None         # items: the ContainerSpec they were placed in (shelf scenes)
    item_id: int | None = None              # packaging: the item it wraps (it moves with that item's pose)


class ContainerSpec(Spec):
    """One shelf compartment: the free space items were dropped into, axis-aligned in the world, open towards -y
    (the camera side). `object_id` is the object whose walls enclose it (a bin, or the shelf model)."""

    container_id: int
    object_id: int
    lo: Vec3
    hi: Vec3
    occupancy: float            # summed volume of the items placed in it / its inner volume


class CropSpec(Spec):
    """A compartment's window in `view` (and, for a stereo pair, the same window in the right view): written under
    crops/c{container_id:03d}/ with every per-view output and its own K."""

    container_id: int
    view: str
    box: tuple[int, int, int, int]     # x0, y0, x1, y1 in the full image, end exclusive
    band_count: int
    items: tuple[int, ...]             # instance ids placed in the compartment
    occupancy: float


class BarrierSpec(Spec):
    """A see-through shape that paired renders leave out (rgb_nobarrier). `ignored` barriers (elastic bands, soft
    film) are transparent to `depth` and marked in barrier_mask; others (hard plastic) are solid ground truth.
    Its geometry is a pure function of `kind` and `params` (datagen/barriers.py)."""

    instance_id: int
    kind: Literal["elastic_band", "soft_wrap", "hard_shell", "card", "asset_part"]
    ignored: bool
    semantic_id: int
    material_class: int
    material: MaterialSpec
    params: dict[str, Any]                  # elastic_band: start, end, width, thickness, sag, bow, twist_deg;
                                            # packaging: its shape parameters (datagen/packaging.py);
                                            # asset_part: {"part": index of the item's part it draws}
    container_id: int | None = None
    item_id: int | None = None              # packaging: the item it wraps; its geometry follows the item's pose


class FloorSpec(Spec):
    type: Literal["plane"] = "plane"
    normal: Vec3 = (0.0, 0.0, 1.0)
    height: float = 0.0
    half_extent: float = 5.0
    instance_id: int = 0
    semantic_id: int = 1
    material_class: int = 1
    material: MaterialSpec


class EnvironmentSpec(Spec):
    type: Literal["constant", "hdri", "sky", "studio"]
    radiance: float = 1.0       # constant: uniform radiance; hdri: scale; sky / studio: mean radiance
    path: str | None = None     # hdri: the file drawn (as written in the recipe, joined with its folder)
    rotation_deg: float = 0.0   # about world z
    seed: int | None = None     # sky / studio: the procedural map's seed (datagen/textures.py)
    params: dict[str, Any] = {}  # sky / studio: the sampled look
    peak: float | None = None   # hdri: pixels brighter than peak x the map's mean luminance are dimmed to it


class EmissionSpec(Spec):
    """What a light emits: an RGB colour, a black body or a named illuminant (materials/illuminants.yaml).

    Spectral kinds are scaled so the emitted luminance Y equals `radiance`; "rgb" emits radiance x color."""

    spectrum: str
    radiance: float
    temperature_k: float | None = None
    color: Vec3 = (1.0, 1.0, 1.0)


class SphereLightSpec(Spec):
    position: Vec3
    radius: float
    emission: EmissionSpec


class PanelLightSpec(Spec):
    """A rectangular ceiling panel facing down, its face tilted `tilt_deg` about its own x (length) axis, then
    turned by `yaw_deg` about the vertical: a positive tilt turns the face towards the panel's +y side."""

    center: Vec3
    size: tuple[float, float]   # x, y extents (m) before yaw
    yaw_deg: float
    emission: EmissionSpec
    tilt_deg: float = 0.0


class LightsSpec(Spec):
    environment: EnvironmentSpec
    sphere: SphereLightSpec | None = None
    panels: tuple[PanelLightSpec, ...] = ()


class CameraSpec(Spec):
    name: str
    width: int
    height: int
    fov_x_deg: float
    K: Matrix3
    world_to_camera: Matrix4    # OpenCV frame: x right, y down, z forward
    baseline: float | None = None                   # stereo views: m between left and right
    stereo_pair: tuple[str, str] | None = None      # stereo views: [left, right] view names


class AutoExposureSpec(Spec):
    """Auto exposure (render/exposure.py): the aim, and once the scene is rendered, what was metered. A spec
    with `metered_median` set keeps its recorded `exposure` when re-rendered, so a rerender matches exactly."""

    key: float                  # median luminance of the valid pixels aimed at (linear, 1 = white)
    clip_share: float           # most pixels allowed at white
    metered_median: float | None = None      # median luminance (linear, exposure 1) of the valid pixels metered
    metered_highlight: float | None = None   # the (1 - clip_share) quantile of the brightest channel of the
                                             # valid pixels, exposure 1
    metered_frame_highlight: float | None = None   # the same over every pixel, at exposure.FRAME_CLIP_SHARE
    key_exposure: float | None = None        # key / metered_median: the exposure before the highlight limit


class ToneSpec(Spec):
    """The tone curve from exposed linear radiance to the PNG (scene_dir/tone.py)."""

    curve: Literal["clip", "shoulder"] = "clip"   # clip: PNG = sRGB(clip(exposure x linear)), DESIGN.md's
    knee: float = 0.5           # shoulder: linear up to here (display-linear units, 1 = white) ...
    white: float = 16.0         # ... then a highlight shoulder reaching white at this exposed value


class RenderSpec(Spec):
    spp: int
    max_depth: int
    rr_depth: int = 8               # Russian roulette from this depth (8: what scene.json files written before it
                                    # was recorded rendered with)
    exposure: float                 # PNG = sRGB(tone(exposure x linear)); with auto_exposure: the metered one
    tone: ToneSpec = ToneSpec()     # clip unless the recipe asks for the shoulder
    seed: int
    auto_exposure: AutoExposureSpec | None = None   # None: `exposure` fixed by the recipe
    linear_exr: bool = False
    camera_response: str = "cie"    # "cie" (CIE 1931 -> sRGB) or a sensor in materials/cameras.yaml
    depth_back: bool = False        # also write depth_back.exr and object_depth.exr
    integrator: str = "auto"        # path, datagen_path, or auto: datagen_path when the scene has thin sheets
    sampler: str = "independent"    # Mitsuba sampler of the sensors (recipes default to the measured best)
    paired: bool = False            # write rgb_nobarrier / depth_first / barrier_mask even with no barrier
                                    # (shelf, tabletop: every sample of the dataset has the same files)
    packaging_mask: bool = False    # write packaging.png (tabletop)
    denoise: str = "none"           # oidn (render/denoise.py; films use a box pixel filter) or none
    denoiser_version: str | None = None   # the OIDN version that denoised (pyoidn's)
    guide_spp: int = 8              # samples per pixel of the denoiser's albedo / normal pass
    keep_noisy: bool = False        # also write the raw images beside the denoised ones
    target_error: float | None = None   # adaptive sampling (render/adaptive.py): tile relMSE to reach; None: off
    max_spp: int | None = None          # adaptive sampling: most samples per pixel
    barrier_spp_factor: int = 1         # x spp where a band is the first surface, and 8 px around (barrier_samples.py)
    clamp: float | None = None          # biased firefly clamp of indirect contributions; None: off
    wavelengths: str = "film"           # lamps: drawn from the lamps' spectra where datagen's render loop renders
                                        # (render/wavelengths.py); film: Mitsuba's own density
    light_selection: str = "uniform"    # visible: emitter sampling weights from the light each casts on what the
                                        # cameras see (render/light_selection.py); uniform: Mitsuba's default


class ActiveStereoSpec(Spec):
    """A simulated active-stereo depth camera at each view: IR-like images under a random-dot projector."""

    baseline: float             # m, right camera along the view's +x
    spp: int
    dot_density: float          # share of projector pixels that are dots
    dot_resolution: int         # projector pattern pixels per side
    projector_power: float      # Mitsuba projector `scale`
    projector_fov_deg: float
    ambient: float              # constant ambient radiance (the sun / room IR a real sensor also sees)
    block_size: int             # SGBM matching block
    min_depth: float            # nearest depth searched: SGBM's range is fx * baseline / min_depth


class NoiseSpec(Spec):
    sigma_per_m2: float         # depth-dependent Gaussian: sigma = sigma_per_m2 * z^2
    edge_dropout: float         # probability of dropping a pixel within edge_px of a depth edge
    edge_px: int
    dropout: float              # probability of dropping any pixel


class CameraNoiseSpec(Spec):
    """The colour camera's noise, drawn per scene (datagen/render/camera_noise.py has the model)."""

    full_well: float            # electrons at the sensor's white (render/exposure.py sensor_white), binned pixel
    read_noise: float           # electrons, Gaussian, binned pixel
    vignetting: float           # 0 none .. 1 full cos^4 falloff
    bayer: bool                 # RGGB mosaic, then OpenCV's demosaic
    seed: int
    binning: float = 1.0        # sensor pixels per rendered pixel (full well x N, read noise x sqrt N)


class SensorSpec(Spec):
    seed: int
    active_stereo: ActiveStereoSpec | None = None
    noise: NoiseSpec | None = None


class PhysicsRecord(Spec):
    steps: int
    settled: bool
    require_inside: bool = True     # items had to end inside their tote (datagen verify checks it again)
    time_step: float = 1 / 240      # what datagen verify re-simulates with
    friction: float = 0.6
    rolling_friction: float = 1e-4


class OverlayRecord(Spec):
    """A scene made by `datagen overlay` (datagen/overlay/): rendered bands composited over a real photograph
    rather than a rendered scene, so `objects` is empty and the floor a placeholder (half_extent 0)."""

    photos: tuple[str, ...]             # per view, the photo's file name (as found in PHOTOS)
    photo_sha256: tuple[str, ...]       # per view, of the photo file's bytes
    depth: tuple[str | None, ...]       # per view, the aligned depth file used, or None (bands at a recipe distance)
    recipe: str                         # the overlay recipe's file name
    bands: dict[str, Any]               # per band instance id: placement and band hue / saturation / lightness draws
    augment: dict[str, Any]             # whole-image augmentation draws ({} when the recipe turns them off)
    haze: dict[str, Any]                # per band instance id: blurred share and angular spread of the hazy lobe


class SceneSpec(Spec):
    code_version: str
    recipe_name: str
    recipe_hash: str
    dataset_seed: int
    scene_index: int
    attempt: int
    views: tuple[str, ...]
    render: RenderSpec
    floor: FloorSpec
    objects: tuple[ObjectSpec, ...]
    barriers: tuple[BarrierSpec, ...] = ()
    containers: tuple[ContainerSpec, ...] = ()
    crops: tuple[CropSpec, ...] = ()
    lights: LightsSpec
    cameras: tuple[CameraSpec, ...]
    classes: dict[str, dict[str, str]]      # {"semantic": {id: name}, "material": {id: name}}
    physics: PhysicsRecord | None = None
    sensor: SensorSpec | None = None        # sensor-like depth (depth_sensor.exr), off unless the recipe asks
    camera_noise: CameraNoiseSpec | None = None   # the colour camera's shot / read noise on rgb*.png
    overlay: OverlayRecord | None = None    # `datagen overlay` scenes: the photo and the draws (absent otherwise)

    @model_serializer(mode="wrap")
    def _without_absent_overlay(self, handler):
        # rendered scenes' scene.json stays byte for byte what it was before overlays existed
        data = handler(self)
        if isinstance(data, dict) and data.get("overlay") is None:
            data.pop("overlay", None)
        return data

    @model_validator(mode="after")
    def _consistent(self):
        if self.views != tuple(c.name for c in self.cameras):
            raise ValueError(f"views {self.views} must list the cameras' names in order")
        packaging = {o.instance_id for o in self.objects if o.role == "packaging"}
        ids = [o.instance_id for o in self.objects] + [b.instance_id for b in self.barriers
                                                       if b.instance_id not in packaging]
        if len(set(ids)) != len(ids) or any(not 0 < i < 65536 for i in ids):
            raise ValueError(f"instance ids must be unique in 1..65535, got {ids}")
        return self

    def to_json(self) -> str:
        """Canonical text of scene.json: no timestamps, hosts or absolute paths, stable key order."""
        return json.dumps(self.model_dump(mode="json"), indent=1) + "\n"

    @classmethod
    def from_json(cls, text: str) -> "SceneSpec":
        return cls.model_validate_json(text)

    def items(self) -> tuple[ObjectSpec, ...]:
        return tuple(o for o in self.objects if o.role == "item")
