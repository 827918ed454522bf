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

from .distributions import Constant, Dist, Frozen, Uniform, check_dist, parse_dist

MATERIAL_FAMILIES = ("diffuse", "metal", "plastic", "glass")


class RecipeError(ValueError):
    """A recipe that cannot be used; the message names file, key and expectation."""


def D(lo: float | None = None, hi: float | None = None, size: int = 1, strict_lo: bool = False):
    """A distribution-valued recipe field whose samples must lie in [lo, hi] (or (lo, hi] with strict_lo)."""
    return Annotated[Dist, BeforeValidator(parse_dist),
                     AfterValidator(partial(check_dist, lo=lo, hi=hi, size=size, strict_lo=strict_lo))]


class RenderCfg(Frozen):
    spp: int = Field(64, gt=0)
    max_depth: int = Field(16, ge=1, description="path length; glass needs 12+")
    exposure: float = Field(1.0, gt=0)
    linear_exr: bool = False


class CameraCfg(Frozen):
    resolution: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] = (256, 256)
    fov_deg: float = Field(55.0, gt=0, lt=180, description="horizontal field of view")
    height: D(lo=0, strict_lo=True) = Constant(value=0.85)
    xy_jitter: D(size=2) = Constant(value=(0.0, 0.0))
    target_jitter: D(size=3) = Constant(value=(0.0, 0.0, 0.0))


class ToteCfg(Frozen):
    inner_size: D(lo=0, strict_lo=True, size=3) = Constant(value=(0.4, 0.3, 0.15))
    wall_thickness: D(lo=0, strict_lo=True) = Constant(value=0.01)
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.2, 0.3, 0.5))
    yaw_deg: D() = Constant(value=0.0)


class FloorCfg(Frozen):
    color: D(lo=0, hi=1, size=3) = Constant(value=(0.3, 0.3, 0.3))
    half_extent: float = Field(5.0, gt=0)


class ObjectsCfg(Frozen):
    count: D(lo=1) = Constant(value=5.0)
    pool: tuple[str, ...] = Field(min_length=1, description="asset ids, 'category:NAME', 'tag:NAME', 'origin:bundled|library|primitive' or '*'")
    size: D(lo=0, strict_lo=True) = Constant(value=0.08)     # largest extent of analytic primitives (m)
    scale: D(lo=0, strict_lo=True) = Constant(value=1.0)     # stored assets: 1 = their true, metric size
    materials: dict[Literal["diffuse", "metal", "plastic", "glass", "asset"], float] = Field(
        default_factory=lambda: {"diffuse": 1.0}, min_length=1)
    drop_gap: float = Field(0.01, ge=0, description="vertical gap between stacked spawn spheres")

    @field_validator("materials")
    @classmethod
    def _weights(cls, v):
        if any(w < 0 for w in v.values()) or sum(v.values()) <= 0:
            raise ValueError("material weights must be >= 0 and not all zero")
        return v

    @field_validator("count")
    @classmethod
    def _integer_count(cls, v):
        low, high = v.bounds()
        if isinstance(v, Uniform) or any(x != math.floor(x) for x in (*low, *high)):
            raise ValueError("object count must be whole numbers: use randint, choice or a constant")
        return v


class EnvironmentCfg(Frozen):
    type: Literal["constant", "hdri"] = "constant"
    radiance: D(lo=0) = Constant(value=0.8)
    path: str | None = None
    rotation_deg: D() = Constant(value=0.0)

    @model_validator(mode="after")
    def _path_given(self):
        if self.type == "hdri" and not self.path:
            raise ValueError("an hdri environment needs a path (the .hdr/.exr file)")
        return self


class SphereLightCfg(Frozen):
    radius: D(lo=0, strict_lo=True) = Constant(value=0.05)
    height: D(lo=0, strict_lo=True) = Constant(value=1.2)
    offset_xy: D(size=2) = Constant(value=(0.3, 0.2))
    radiance: D(lo=0, strict_lo=True) = Constant(value=30.0)   # no light wanted: `sphere: null`
    color: D(lo=0, hi=1, size=3) = Constant(value=(1.0, 1.0, 1.0))


class LightingCfg(Frozen):
    environment: EnvironmentCfg = EnvironmentCfg()
    sphere: SphereLightCfg | None = SphereLightCfg()


class PhysicsCfg(Frozen):
    time_step: float = Field(1 / 240, gt=0, le=0.05)
    max_steps: int = Field(4800, gt=0)
    check_every: int = Field(24, gt=0)
    linear_threshold: float = Field(0.005, gt=0, description="m/s below which a body counts as at rest")
    angular_threshold: float = Field(0.05, gt=0, description="rad/s")
    friction: float = Field(0.6, ge=0)
    containment_tolerance: float = Field(0.005, ge=0, description="m an object may reach past the tote's inner walls")


class Recipe(Frozen):
    name: str
    render: RenderCfg = RenderCfg()
    camera: CameraCfg = CameraCfg()
    tote: ToteCfg = ToteCfg()
    floor: FloorCfg = FloorCfg()
    objects: ObjectsCfg
    lighting: LightingCfg = LightingCfg()
    physics: PhysicsCfg = PhysicsCfg()
    max_attempts: int = Field(4, ge=1, description="tries per scene, each with a derived sub-seed")

    def with_overrides(self, *, spp: int | None = None, resolution: tuple[int, int] | None = None) -> "Recipe":
        render = self.render if spp is None else self.render.model_copy(update={"spp": spp})
        camera = self.camera if resolution is None else self.camera.model_copy(update={"resolution": resolution})
        return self.model_copy(update={"render": render, "camera": camera})

    def digest(self) -> str:
        """sha256 of the canonical JSON of the validated recipe (recorded in every scene.json)."""
        text = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


def _allowed_keys(model: type[Frozen], loc: tuple) -> list[str] | None:
    """Field names of the model found by walking `loc` (best effort, for 'unknown key' messages)."""
    for part in loc:
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        ann = field.annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        nxt = next((c for c in candidates if isinstance(c, type) and issubclass(c, Frozen)), None)
        if nxt is None:
            return None
        model = nxt
    return sorted(model.model_fields)


def format_errors(path: Path | str, err: ValidationError, root: type[Frozen] = Recipe) -> str:
    lines = []
    for e in err.errors():
        loc = tuple(p for p in e["loc"] if p != "[key]")   # pydantic marks bad dict keys with "[key]"
        key = ".".join(str(p) if isinstance(p, str) else f"[{p}]" for p in loc).replace(".[", "[") or "(top level)"
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(root, loc[:-1])
            msg = "unknown key" + (f"; expected one of: {', '.join(allowed)}" if allowed else "")
        elif e["type"] == "missing":
            msg = "required key is missing"
        else:
            msg = e["msg"].removeprefix("Value error, ")
            if "input" in e and e["type"] != "value_error":
                msg += f" (got {e['input']!r})"
        lines.append(f"{path}: {key}: {msg}")
    return "\n".join(lines)


def parse_recipe(data: Any, source: str = "<recipe>") -> Recipe:
    if not isinstance(data, dict):
        raise RecipeError(f"{source}: (top level): expected a mapping of recipe keys, got {type(data).__name__}")
    try:
        return Recipe.model_validate(data)
    except ValidationError as e:
        raise RecipeError(format_errors(source, e)) from None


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
    if env.type == "hdri":
        hdri = Path(env.path).resolve()
        if not hdri.is_file():
            raise RecipeError(f"{path}: lighting.environment.path: HDRI file {env.path!r} not found (looked at {hdri})")
    return recipe
