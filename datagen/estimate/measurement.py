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


def calibration_steps(measured: Size, full: Size) -> dict[str, Size]:
    """The sizes one scene is rendered at besides the measured size: "pixels", twice the width and height, when
    the resolution was overridden, and "samples", 4x the spp, when the spp was; none at the recipe's own size.
    Render time has a part that grows with pixels and one that grows with samples, so a step in each tells them
    apart. 4x: wide enough that timing noise on a shared machine does not swamp the growth."""
    steps = {}
    if (measured.width, measured.height) != (full.width, full.height):
        steps["pixels"] = Size(2 * measured.width, 2 * measured.height, measured.spp)
    if measured.spp != full.spp:
        steps["samples"] = Size(measured.width, measured.height, 4 * measured.spp)
    return steps


# stages that wait on the disk or the network: their wall seconds count on the CPU clock too (fsync waits are
# time a worker spends, and use no CPU)
WALL_STAGES = frozenset({"write", "upload"})


@dataclass(frozen=True)
class SceneTiming:
    index: int
    size: Size
    seconds: dict[str, float]           # wall seconds per stage, as the run log records them
    cpu_seconds: dict[str, float]       # the worker process's CPU seconds per stage (all its threads)
    compile_seconds: dict[str, float]   # the wall seconds of each stage that Dr.Jit spent making kernels
    bytes: int                          # the scene directory on disk (sum of its files' sizes)
    process_cpu_seconds: float          # the worker's CPU seconds from its start to this scene's end

    def steady(self, clock: str) -> dict[str, float]:
        """Seconds per stage by `clock` (wall or cpu; WALL_STAGES always wall) without kernel making: what the
        same scene costs a worker that has its kernels. Kernel making's CPU share is taken to be its stage's
        (cpu / wall)."""
        return {name: self._clocked(clock, name) * (1 - self._compile_share(name)) for name in self.seconds}

    def compile_total(self, clock: str) -> float:
        return sum(self._clocked(clock, name) * self._compile_share(name) for name in self.seconds)

    def _clocked(self, clock: str, name: str) -> float:
        return self.cpu_seconds.get(name, 0.0) if clock == "cpu" and name not in WALL_STAGES else self.seconds[name]

    def _compile_share(self, name: str) -> float:
        wall = self.seconds[name]
        return min(1.0, self.compile_seconds.get(name, 0.0) / wall) if wall > 0 else 0.0


@dataclass(frozen=True)
class Measurement:
    warmup: SceneTiming                 # scene 0 as the worker's first scene: its start-up fell in it
    scenes: tuple[SceneTiming, ...]     # then scenes 0..k-1 at the estimate's size, in order: the steady state
    first_wall_seconds: float           # from starting the worker process to the warm-up's result
    steps: dict[str, SceneTiming]       # one of `scenes` again at each of calibration_steps, in the same worker
    variant: str
    threads: int                        # the worker's renderer threads
    pinned: bool                        # the worker ran on one core
    clock: str                          # what the model counts: "cpu" (CPU variants) or "wall" (a GPU's time)

    @property
    def calibrated(self) -> SceneTiming | None:
        """The measured scene that `steps` rendered again at other sizes."""
        index = next((step.index for step in self.steps.values()), None)
        return next((s for s in self.scenes if s.index == index), None)

    @property
    def first_seconds(self) -> float:
        """The worker's start and first scene together, by `clock`."""
        return self.warmup.process_cpu_seconds if self.clock == "cpu" else self.first_wall_seconds

    @property
    def core_share(self) -> float:
        """CPU seconds over wall seconds of the measured scenes: below 1 / threads, the worker waited for its
        core (other jobs on the machine) or for the GPU."""
        cpu = sum(sum(s.cpu_seconds.values()) for s in self.scenes)
        wall = sum(sum(s.seconds.values()) for s in self.scenes)
        return cpu / wall if wall > 0 else 1.0
