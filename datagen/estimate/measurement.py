"""What an estimate measured: the size each scene was rendered at, and per scene the seconds of each pipeline
stage, the part of them spent compiling kernels, and its directory's bytes. Plain data, no rendering."""
from __future__ import annotations

from dataclasses import dataclass

from datagen.recipe.models import Recipe


@dataclass(frozen=True)
class Size:
    width: int
    height: int
    spp: int

    @classmethod
    def of(cls, recipe: Recipe) -> "Size":
        width, height = recipe.camera.resolution
        return cls(width, height, recipe.render.spp)

    @property
    def pixels(self) -> int:
        return self.width * self.height

    @property
    def pixel_samples(self) -> int:
        return self.pixels * self.spp

    def label(self) -> str:
        return f"{self.width}x{self.height}, {self.spp} spp"

    def overrides(self) -> dict:
        """The `Recipe.with_overrides` arguments that render at this size."""
        return {"spp": self.spp, "resolution": (self.width, self.height)}


def calibration_size(measured: Size, full: Size) -> Size | None:
    """The second size one scene is rendered at, or None when the estimate is rendered at the recipe's own size.
    Twice the width and height (4x the pixels and pixel-samples), or 4x the spp when only spp was overridden:
    a wide enough step that timing noise on a shared machine does not swamp the growth."""
    if measured == full:
        return None
    if (measured.width, measured.height) != (full.width, full.height):
        return Size(2 * measured.width, 2 * measured.height, measured.spp)
    return Size(measured.width, measured.height, 4 * measured.spp)


@dataclass(frozen=True)
class SceneTiming:
    index: int
    size: Size
    seconds: dict[str, float]           # wall seconds per stage, as the run log records them
    compile_seconds: dict[str, float]   # the part of each stage Dr.Jit spent making kernels
    bytes: int                          # the scene directory on disk (sum of its files' sizes)

    @property
    def steady(self) -> dict[str, float]:
        """Seconds per stage without kernel making: what the same scene costs a worker that has the kernels."""
        return {name: max(0.0, s - self.compile_seconds.get(name, 0.0)) for name, s in self.seconds.items()}

    @property
    def compile_total(self) -> float:
        return sum(self.compile_seconds.values())


@dataclass(frozen=True)
class Measurement:
    scenes: tuple[SceneTiming, ...]     # scenes 0..k-1 at the estimate's size, in order; [0] was the worker's first
    first_wall_seconds: float           # from starting the worker process to scene 0's result
    calibration: SceneTiming | None     # scenes[-1] once more at calibration_size, in the same worker
    variant: str
    threads: int                        # the worker's renderer threads
    pinned: bool                        # the worker ran on one core
