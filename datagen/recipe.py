"""Recipes (scenes/*.yaml) validated into frozen models; every error names the file, the key and what was expected."""
from __future__ import annotations

import hashlib
import json
import math
from functools import partial
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import AfterValidator, BeforeValidator, Field, ValidationError, field_validator, model_validator

from . import spectra
from .distributions import Choice, Constant, Dist, Frozen, Uniform, check_dist, parse_dist
from .material_families import FamilyCfg, load_family
from .validation import format_errors

HDRI_SUFFIXES = (".hdr", ".exr")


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


class RenderCfg(Frozen):
    spp: int = Field(64, gt=0)
    max_depth: int = Field(16, ge=1, description="path length; glass needs 12+")
    exposure: float = Field(1.0, gt=0)
    linear_exr: bool = False
    camera_response: str = Field("cie", description="cie, or a sensor of materials/cameras.yaml")
    depth_back: bool = Field(False, description="write depth_back.exr / object_depth.exr (object thickness per pixel)")
    integrator: Literal["auto", "path", "datagen_path"] = Field(
        "auto", description="auto: datagen_path (light through thin sheets) when the scene has any, else path")
    sampler: Literal["independent", "stratified", "multijitter", "ldsampler"] = Field(
        "multijitter", description="measured best at equal time (README, Integrator)")

    @field_validator("camera_response")
    @classmethod
    def _known_camera(cls, v):
        known = ("cie", *sorted(spectra.camera_responses()))
        if v not in known:
            raise ValueError(f"unknown camera response {v!r}; expected one of {', '.join(known)}")
        return v


class RigCfg(Frozen):
    """Several cameras looking at the tote's centre: evenly spaced on a horizontal ring, or at given positions."""

    count: int = Field(6, ge=2, le=64, description="ring views (ignored when `positions` is given)")
    radius: D(lo=0, strict_lo=True) = Constant(value=0.45)      # m from the vertical through the target
    height: D(lo=0, strict_lo=True) = Constant(value=0.65)      # m above the floor
    start_deg: D() = Constant(value=0.0)                        # azimuth of view0; the others follow anticlockwise
    jitter: D(size=3) = Constant(value=(0.0, 0.0, 0.0))         # per view position offset (m), drawn per view
    positions: tuple[tuple[float, float, float], ...] | None = Field(None, min_length=2, description=
                                                                     "explicit camera positions (m), instead of a ring")


class CameraCfg(Frozen):
    resolution: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] = (256, 256)
    fov_deg: float = Field(55.0, gt=0, lt=180, description="horizontal field of view")
    height: D(lo=0, strict_lo=True) = Constant(value=0.85)
    xy_jitter: D(size=2) = Constant(value=(0.0, 0.0))
    target_jitter: D(size=3) = Constant(value=(0.0, 0.0, 0.0))
    rig: RigCfg | None = Field(None, description="a multi-view rig (views view0..); replaces the single cam0")


class ToteCfg(Frozen):
    inner_size: D(lo=0, strict_lo=True, size=3) = Constant(value=(0.4, 0.3, 0.15))
    wall_thickness: D(lo=0, strict_lo=True) = Constant(value=0.01)
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.2, 0.3, 0.5))
    yaw_deg: D() = Constant(value=0.0)
    probability: float = Field(1.0, ge=0, le=1, description="share of scenes that have a tote (else items land on the floor)")


class FloorCfg(Frozen):
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.3, 0.3, 0.3))
    half_extent: float = Field(5.0, gt=0)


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
    known = spectra.spectrum_kinds()
    for name in names:
        if name not in known:
            raise ValueError(f"unknown spectrum {name!r}; expected one of {', '.join(known)}")
    return Choice.model_validate(value) if isinstance(value, dict) else value


Spectrum = Annotated[Any, BeforeValidator(_spectrum)]


class EnvironmentCfg(Frozen):
    type: Literal["constant", "hdri", "sky", "studio"] = "constant"
    radiance: D(lo=0) = Constant(value=0.8)
    path: str | None = Field(None, description="hdri: an .hdr/.exr file, or a folder of them (one drawn per scene)")
    rotation_deg: D() = Constant(value=0.0)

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


class LightingCfg(Frozen):
    environment: EnvironmentCfg = EnvironmentCfg()
    sphere: SphereLightCfg | None = SphereLightCfg()    # no light wanted: `sphere: null`
    panels: PanelsCfg | None = None


class PhysicsCfg(Frozen):
    time_step: float = Field(1 / 240, gt=0, le=0.05)
    max_steps: int = Field(4800, gt=0)
    check_every: int = Field(24, gt=0)
    linear_threshold: float = Field(0.005, gt=0, description="m/s below which a body counts as at rest")
    angular_threshold: float = Field(0.05, gt=0, description="rad/s")
    friction: float = Field(0.6, ge=0)
    rolling_friction: float = Field(1e-4, ge=0, description="rolling and spinning resistance of items (Bullet units: m)")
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


class Recipe(Frozen):
    name: str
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


def _with_families(recipe: Recipe, source: str) -> Recipe:
    """The recipe with every family its objects.materials names, so the recipe hash covers their ranges."""
    families = dict(recipe.material_families)
    for key in recipe.objects.materials:
        if key == "asset":
            continue
        name, _, variant = key.partition("/")
        if name not in families:
            try:
                families[name] = load_family(name)
            except ValueError as e:
                raise RecipeError(f"{source}: objects.materials.{key}: {e}") from None
        if variant and variant not in families[name].variants:
            raise RecipeError(f"{source}: objects.materials.{key}: family {name!r} has no variant {variant!r}; "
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


def hdri_files(path: str) -> list[str]:
    """The HDRIs an environment path names: the file itself, or a folder's .hdr/.exr files in name order (each
    as the path written in the recipe joined with the file name)."""
    folder = Path(path)
    if not folder.resolve().is_dir():
        return [path] if folder.resolve().is_file() else []
    return [str(folder / p.name) for p in sorted(folder.resolve().iterdir()) if p.suffix.lower() in HDRI_SUFFIXES]


def load_recipe(path: str | Path) -> Recipe:
    """Read and validate a recipe file. An HDRI path is kept as written (so scene.json and the recipe hash do not
    depend on where the checkout lives); relative paths are resolved against the working directory."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise RecipeError(f"{path}: recipe file not found") from None
    except yaml.YAMLError as e:
        raise RecipeError(f"{path}: not valid YAML: {e}") from None
    recipe = parse_recipe(data, str(path))
    env = recipe.lighting.environment
    if env.type == "hdri" and not hdri_files(env.path):
        raise RecipeError(f"{path}: lighting.environment.path: no HDRI at {env.path!r} (looked for a file, or a folder "
                          f"of {'/'.join(HDRI_SUFFIXES)} files, at {Path(env.path).resolve()})")
    return recipe
