"""A scene's cost at any size, from what an estimate measured (measurement.py). Pure arithmetic.

Each pipeline stage is one of three kinds:
- fixed: sample, asset_load, physics, scene_build (and upload): the same at every resolution and spp;
- per-pixel: ground_truth (one ray per pixel), denoise (with its guide pass at the recipe's own guide_spp),
  camera_noise, sensor_depth, write, and any stage not named here: grow with pixels, not with spp;
- per-sample: render (path tracing): grows with pixels x spp.

A growing stage is c + g x (x = pixels or pixel-samples). The same scene rendered at two sizes gives, per stage,
the share g x / (c + g x) of its time that grows; the mean steady-state time of the measured scenes is split by
that share, and its growing part scaled by the size ratio. The scene directory's bytes are split and scaled the
same way, by pixels.
"""
from __future__ import annotations

from dataclasses import dataclass

from datagen.estimate.measurement import Measurement, SceneTiming, Size

FIXED = frozenset({"sample", "asset_load", "physics", "scene_build", "upload"})
PER_SAMPLE = frozenset({"render"})


def kind(stage: str) -> str:
    return "fixed" if stage in FIXED else "per_sample" if stage in PER_SAMPLE else "per_pixel"


def extent(stage_kind: str, size: Size) -> int:
    """What a stage of this kind grows with, at `size`."""
    return {"fixed": 1, "per_pixel": size.pixels, "per_sample": size.pixel_samples}[stage_kind]


def growing_share(a: float, b: float, xa: float, xb: float) -> float:
    """The share of `a` (a value at extent xa) that grows in proportion to the extent, from the same quantity `b`
    at extent xb: with a = c + g xa and b = c + g xb it is g xa / a. Clamped to [0, 1]: on a busy machine a
    stage can look as if it shrank, or grew faster than in proportion."""
    if xb == xa or a <= 0:
        return 0.0
    return min(1.0, max(0.0, (b - a) / (xb - xa) * xa / a))


@dataclass(frozen=True)
class StageCost:
    name: str
    kind: str
    measured_seconds: float    # mean steady-state seconds at the measured size
    growing_share: float       # of measured_seconds, the part that grows with the stage's extent
    seconds: float             # at the target size


@dataclass(frozen=True)
class SceneCost:
    """One scene on one worker in steady state, at `size`, plus the worker's one-off start."""
    size: Size
    stages: tuple[StageCost, ...]
    one_off_seconds: float      # per worker process: start, kernel palette, kernel compile or disk-cache load
    bytes: float                # per scene directory
    bytes_growing_share: float

    @property
    def seconds(self) -> float:
        return sum(s.seconds for s in self.stages)

    def seconds_of(self, stage_kind: str) -> float:
        return sum(s.seconds for s in self.stages if s.kind == stage_kind)


def _mean(values) -> float:
    values = list(values)
    return sum(values) / len(values)


def steady_seconds(measurement: Measurement) -> dict[str, float]:
    """Mean seconds per stage over the measured scenes (the warm-up left out), kernel making taken out."""
    steady = [s.steady(measurement.clock) for s in measurement.scenes]
    names = dict.fromkeys(name for s in measurement.scenes for name in s.seconds)
    return {name: _mean(s.get(name, 0.0) for s in steady) for name in names}


def one_off_seconds(measurement: Measurement) -> float:
    """What a worker pays once: its start and first scene (the warm-up) above the same scene rendered again in
    steady state, plus kernels made in its later scenes (a stereo recipe's second kernel)."""
    again = measurement.scenes[0]
    extra = measurement.first_seconds - sum(again.steady(measurement.clock).values())
    return max(0.0, extra + sum(s.compile_total(measurement.clock) for s in measurement.scenes))


def _shares(a: SceneTiming | None, b: SceneTiming | None, clock: str) -> tuple[dict[str, float], float]:
    """Per stage, and for bytes, the growing share from the scene measured at two sizes (none: nothing grows)."""
    if a is None or b is None:
        return {}, 0.0
    shares, at_b = {}, b.steady(clock)
    for name, seconds in a.steady(clock).items():
        k = kind(name)
        if k != "fixed":
            shares[name] = growing_share(seconds, at_b.get(name, 0.0), extent(k, a.size), extent(k, b.size))
    return shares, growing_share(a.bytes, b.bytes, a.size.pixels, b.size.pixels)


def scene_cost(measurement: Measurement, target: Size) -> SceneCost:
    """The cost of a scene at `target`; at the measured size it is the measured means themselves."""
    measured = measurement.scenes[0].size
    calibrated = measurement.calibration
    shares, bytes_share = _shares(measurement.scenes[-1] if calibrated else None, calibrated, measurement.clock)
    stages = []
    for name, seconds in steady_seconds(measurement).items():
        k = kind(name)
        share = shares.get(name, 0.0)
        ratio = extent(k, target) / extent(k, measured)
        stages.append(StageCost(name, k, seconds, share, seconds * (1 - share + share * ratio)))
    mean_bytes = _mean(s.bytes for s in measurement.scenes)
    scaled_bytes = mean_bytes * (1 - bytes_share + bytes_share * target.pixels / measured.pixels)
    return SceneCost(target, tuple(stages), one_off_seconds(measurement), scaled_bytes, bytes_share)


def weak_growth(cost: SceneCost, measurement: Measurement) -> list[str]:
    """A warning when stages are extrapolated far (beyond the calibration step) on a small measured growth: at a
    tiny size a render is mostly per-pass overhead, and its growing share is a small difference of two noisy
    times. Render always counts (it dominates at a recipe's own size); other stages from 10 % of the time."""
    measured, calibrated = measurement.scenes[0].size, measurement.calibration
    total = sum(s.measured_seconds for s in cost.stages) or 1.0
    weak = [s for s in cost.stages if s.kind != "fixed" and s.growing_share < 0.5
            and extent(s.kind, cost.size) > 4 * extent(s.kind, measured)
            and (s.kind == "per_sample" or s.measured_seconds > 0.1 * total)]
    if not weak or calibrated is None:
        return []
    grew = ", ".join(f"{s.name} {100 * s.growing_share:.0f}%" for s in weak)
    return [f"at {measured.label()} little of the time grew with size ({grew}; scene {calibrated.index} at "
            f"{calibrated.size.label()}), so the {cost.size.label()} figures rest on small differences: measure at "
            f"a larger --resolution or --spp"]
