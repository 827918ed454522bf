"""scenes/overlay.yaml: which recipe's bands, materials, lights and render settings to use, and how to place, tint
and augment them. Bad keys fail before any photo is read, with one line naming the file and the key."""
from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import Field, ValidationError

from datagen.recipe.distributions import Choice, Frozen, Uniform
from datagen.recipe.models import D, Recipe, RecipeError, load_recipe
from datagen.recipe.validation import format_errors, yaml_error


class PlaceCfg(Frozen):
    count: D(lo=1) = Choice(choice=[1, 2, 3])
    angle_deg: D() = Uniform(uniform=(-12.0, 12.0))            # band's tilt in the image plane (0: level)
    front_gap: D(lo=0) = Uniform(uniform=(0.02, 0.05))         # m before the nearest surface under the band
    distance: D(lo=0, strict_lo=True) = Uniform(uniform=(0.6, 1.0))   # m from the camera where there is no depth
    behind: float = Field(0.3, gt=0, description="m from the bands to what they cover where there is no depth")
    min_distance: float = Field(0.15, gt=0, description="bands never come nearer the camera than this (m)")
    camera_height: float = Field(1.2, description="m above the lights' floor: where the recipe's lights are")


class HslCfg(Frozen):
    """Each band's tint (its transmittance colour) is set to this hue, given this saturation, and its lightness
    scaled: always drawn and recorded."""

    hue_deg: D() = Uniform(uniform=(0.0, 360.0))
    saturation: D(lo=0, hi=1) = Uniform(uniform=(0.0, 0.35))
    lightness: D(lo=0, hi=1) = Uniform(uniform=(0.8, 1.0))


class AugmentCfg(Frozen):
    """The paper's whole-image augmentations, applied to rgb and rgb_nobarrier alike; off by default."""

    enabled: bool = False
    brightness: D(lo=0, strict_lo=True) = Uniform(uniform=(0.6, 1.2))
    gain: D(lo=0, strict_lo=True, size=3) = Uniform(uniform=((0.9, 0.9, 0.9), (1.1, 1.1, 1.1)))
    box_blur_px: D(lo=0) = Choice(choice=[1, 2, 3, 4])


class RenderOverrides(Frozen):
    spp: int | None = Field(None, gt=0)
    exposure: float | None = Field(None, gt=0)


class OverlayCfg(Frozen):
    name: str = "overlay"
    recipe: str = Field(description="the recipe (relative to this file) whose bands, lighting and render are used")
    render: RenderOverrides = RenderOverrides()
    bands: PlaceCfg = PlaceCfg()
    hsl: HslCfg = HslCfg()
    augment: AugmentCfg = AugmentCfg()


def load_overlay(path: Path) -> tuple[OverlayCfg, Recipe]:
    """The overlay recipe and the recipe it names (a shelf recipe: its shelf.bands draw sizes and materials)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise RecipeError(f"{path}: overlay recipe not found") from None
    except yaml.YAMLError as e:
        raise RecipeError(yaml_error(path, e)) from None
    if not isinstance(data, dict):
        raise RecipeError(f"{path}: (top level): expected a mapping of overlay keys")
    try:
        cfg = OverlayCfg.model_validate(data)
    except ValidationError as e:
        raise RecipeError(format_errors(path, e, OverlayCfg).splitlines()[0]) from None
    base = load_recipe(path.parent / cfg.recipe)
    if base.layout != "shelf":
        raise RecipeError(f"{path}: recipe: {cfg.recipe} has layout {base.layout!r}; expected a shelf recipe (its "
                          "shelf.bands give the bands' sizes and materials)")
    return cfg, base



