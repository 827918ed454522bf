"""Material families (materials/*.yaml): validated parameter ranges, and one random material drawn from them.

A family has a material class (what ground truth reports) and weighted variants; a variant names a Mitsuba
BSDF, distributions for its parameters, where its colour comes from (the object's own look, a random albedo,
or a procedural texture), an optional transmission tint, haze (soft films) and bump map. Every drawn value is
recorded in the MaterialSpec, so scene.json holds the whole material.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    BeforeValidator,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from datagen.recipe.distributions import Choice, Constant, Dist, Frozen, check_dist, parse_dist
from datagen.recipe.resources import MATERIALS_DIR
from datagen.recipe.validation import format_errors, yaml_error

TEXTURE_KINDS = ("noise", "stripes", "checks", "label")   # procedural textures (materials/textures.py)
CLASS_IDS = {"diffuse": 1, "specular": 2, "transparent": 3, "soft_plastic": 4, "hard_plastic": 5}
# Mitsuba's measured spectral IOR presets offered to families (Ni_palik stands in for steel: Mitsuba has no Fe)
METALS = ("Ag", "Al", "Au", "Cr", "Cu", "Hg", "Ir", "Mo", "Ni_palik", "Rh", "Ta", "TiN", "V_palik", "W")
NEUTRAL_METALS = ("Ag", "Al", "Cr", "Ni_palik", "Rh")   # what a coloured metal becomes in textureless scenes
DISTRIBUTIONS = ("ggx", "beckmann")
IOR = (1.0, 3.0)
ALPHA = (0.0, 1.0)
# per BSDF: its parameters and their allowed values (a tuple of names, or a numeric (lo, hi) range)
BSDF_PARAMS: dict[str, dict[str, tuple]] = {
    "diffuse": {},
    "conductor": {"material": METALS},
    "roughconductor": {"material": METALS, "alpha": ALPHA, "distribution": DISTRIBUTIONS},
    "plastic": {"int_ior": IOR},
    "roughplastic": {"int_ior": IOR, "alpha": ALPHA, "distribution": DISTRIBUTIONS},
    "dielectric": {"int_ior": IOR},
    "roughdielectric": {"int_ior": IOR, "alpha": ALPHA, "distribution": DISTRIBUTIONS},
    "thindielectric": {"int_ior": IOR},
}
COLOUR_KEY = {"diffuse": "reflectance", "plastic": "diffuse_reflectance", "roughplastic": "diffuse_reflectance"}
DIELECTRICS = ("dielectric", "roughdielectric", "thindielectric")
HAZE_BSDFS = ("thindielectric", "roughplastic")   # a film's rough-dielectric lobe; a glossy plastic's rougher one
TEXTURELESS_ALBEDO = (0.6, 0.6, 0.6)     # linear; the one colour of every non-transparent textureless object
EXT_IOR = 1.000277                       # air


def _param(value: Any) -> Any:
    """A parameter value: a name, a choice of names, or a numeric distribution."""
    if isinstance(value, str):
        return value
    if isinstance(value, dict) and "choice" in value and all(isinstance(v, str) for v in value["choice"]):
        return Choice.model_validate(value)
    return check_dist(parse_dist(value))


Param = Annotated[Any, BeforeValidator(_param)]
Positive = Annotated[Dist, BeforeValidator(parse_dist)]


def values_of(param) -> tuple[list, tuple[float, float] | None]:
    """(names it can take, numeric range it can take) of a parameter value."""
    if isinstance(param, str):
        return [param], None
    if isinstance(param, Choice) and all(isinstance(v, str) for v in param.choice):
        return list(param.choice), None
    lo, hi = param.bounds()
    return [], (float(lo.min()), float(hi.max()))


class ColourCfg(Frozen):
    """Weights of the colour sources and the range of a random albedo (linear, per channel)."""

    asset: float = Field(0.0, ge=0, description="the object's own texture / vertex colours, when it has them")
    random: float = Field(1.0, ge=0)
    procedural: float = Field(0.0, ge=0)
    range: tuple[float, float] = (0.03, 0.85)

    @model_validator(mode="after")
    def _valid(self):
        if self.asset + self.random + self.procedural <= 0:
            raise ValueError("colour weights must not all be zero")
        if not 0 <= self.range[0] <= self.range[1] <= 1:
            raise ValueError(f"colour range must satisfy 0 <= lo <= hi <= 1, got {list(self.range)}")
        return self


class TextureCfg(Frozen):
    kinds: dict[Literal["noise", "stripes", "checks", "label"], float] = Field(
        default_factory=lambda: {k: 1.0 for k in TEXTURE_KINDS}, min_length=1)
    uv_scale: Positive = Constant(value=1.0)
    frequency: Positive = Constant(value=8.0)     # features (stripes, checks, noise blobs) per tile
    resolution: int = Field(256, ge=16, le=4096)


class BumpCfg(Frozen):
    probability: float = Field(0.0, ge=0, le=1)
    tilt_deg: Positive = Constant(value=8.0)      # RMS tilt of the shading normals
    frequency: Positive = Constant(value=16.0)
    roughness: Positive = Constant(value=1.0)
    uv_scale: Positive = Constant(value=1.0)
    resolution: int = Field(256, ge=16, le=4096)


class TintCfg(Frozen):
    """Transmission tint of dielectrics: per crossing, per channel (Mitsuba `specular_transmittance`)."""

    probability: float = Field(0.0, ge=0, le=1)
    range: tuple[float, float] = (0.6, 1.0)


class VariantCfg(Frozen):
    weight: float = Field(1.0, ge=0)
    bsdf: Literal["diffuse", "conductor", "roughconductor", "plastic", "roughplastic", "dielectric",
                  "roughdielectric", "thindielectric"]
    params: dict[str, Param] = Field(default_factory=dict)
    colour: ColourCfg | None = None
    texture: TextureCfg = TextureCfg()
    tint: TintCfg | None = None
    haze: Param | None = None            # HAZE_BSDFS only: weight of a rough lobe blended in (0..1)
    haze_alpha: Param | None = None
    bump: BumpCfg = BumpCfg()

    @model_validator(mode="after")
    def _fits_bsdf(self):
        allowed = BSDF_PARAMS[self.bsdf]
        for key, value in self.params.items():
            if key not in allowed:
                raise ValueError(f"{self.bsdf} has no parameter {key!r}; it takes: {', '.join(allowed) or 'none'}")
            names, numeric = values_of(value)
            rule = allowed[key]
            if isinstance(rule[0], str):
                bad = [n for n in names if n not in rule] + (["a number"] if numeric else [])
                if bad:
                    raise ValueError(f"{key}: {bad} not allowed; expected one of {', '.join(rule)}")
            elif names or numeric is None or numeric[0] < rule[0] or numeric[1] > rule[1]:
                raise ValueError(f"{key}: values must be numbers in [{rule[0]}, {rule[1]}]")
        if self.colour is not None and self.bsdf not in COLOUR_KEY:
            raise ValueError(f"{self.bsdf} has no colour; `colour` is for {', '.join(COLOUR_KEY)}")
        if self.bsdf in COLOUR_KEY and self.colour is None:
            raise ValueError(f"{self.bsdf} needs a `colour` block (asset / random / procedural weights)")
        if self.tint is not None and self.bsdf not in DIELECTRICS:
            raise ValueError(f"`tint` is for dielectrics ({', '.join(DIELECTRICS)}), not {self.bsdf}")
        if (self.haze is not None or self.haze_alpha is not None) and self.bsdf not in HAZE_BSDFS:
            raise ValueError(f"`haze` (a rough lobe blended in) is for {', '.join(HAZE_BSDFS)} only")
        for key in ("haze", "haze_alpha"):
            value = getattr(self, key)
            if value is not None:
                names, numeric = values_of(value)
                if names or not 0 <= numeric[0] <= numeric[1] <= 1:
                    raise ValueError(f"{key}: values must be numbers in [0, 1]")
        return self


class FamilyCfg(Frozen):
    name: str
    material_class: Literal["diffuse", "specular", "transparent", "soft_plastic", "hard_plastic"]
    description: str = ""
    variants: dict[str, VariantCfg] = Field(min_length=1)

    @field_validator("variants")
    @classmethod
    def _weights(cls, v):
        if sum(x.weight for x in v.values()) <= 0:
            raise ValueError("variant weights must not all be zero")
        return v

    @property
    def class_id(self) -> int:
        return CLASS_IDS[self.material_class]


def family_names(directory: Path = MATERIALS_DIR) -> list[str]:
    return sorted(p.stem for p in directory.glob("*.yaml") if _is_family_file(p))


def _is_family_file(path: Path) -> bool:
    return path.stem not in ("illuminants", "cameras")


def load_family(name: str, directory: Path = MATERIALS_DIR) -> FamilyCfg:
    """Read and validate materials/NAME.yaml; errors name the file and the key."""
    path = directory / f"{name}.yaml"
    if not path.is_file() or not _is_family_file(path):
        raise ValueError(f"unknown material family {name!r}; families in {directory}: {', '.join(family_names(directory))}")
    try:
        data = yaml.safe_load(path.read_text())
        family = FamilyCfg.model_validate(data)
    except yaml.YAMLError as e:
        raise ValueError(yaml_error(path, e)) from None
    except ValidationError as e:
        raise ValueError(format_errors(path, e, FamilyCfg)) from None
    if family.name != name:
        raise ValueError(f"{path}: name: must equal the file name {name!r} (got {family.name!r})")
    return family


# ----------------------------------------------------------------------------------------------- sampling

