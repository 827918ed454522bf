"""A scene's cost at any size, from what an estimate measured (measurement.py). Pure arithmetic.

Each pipeline stage is one of three kinds:
- fixed: sample, asset_load, physics, scene_build (and upload): the same at every resolution and spp;
- per-pixel: ground_truth (one ray per pixel), denoise (with its guide pass at the recipe's own guide_spp),
  camera_noise, sensor_depth, write, and any stage not named here: c + a P (P pixels), not growing with spp;
- per-sample: render (path tracing): c + a P + b P spp.

The measured scene closest to their mean, rendered again with 4x the pixels and with 4x the spp, gives per stage
the shares of its time at the measured size that are a P (pixel share) and b P spp (sample share); since b P spp
grows with pixels too, the sample share is at most what grew with the pixels (on this CPU 4x the spp can cost
more than 4x the pixels, the cost of a sample changing with the size of the wavefront). The mean steady-state
time of the measured scenes is split by these shares, and each part scaled by its size ratio. The scene
directory's bytes are split and scaled the same way, by pixels.
"""
from __future__ import annotations

from dataclasses import dataclass

from datagen.estimate.measurement import Measurement, Size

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
    pixel_share: float         # of measured_seconds, the part that grows with pixels
    sample_share: float        # of measured_seconds, the part that grows with pixels x spp
    seconds: float             # at the target size


@dataclass(frozen=True)
class SceneCost:
    """One scene on one worker in steady state, at `size`, plus the worker's one-off start."""
    size: Size
    stages: tuple[StageCost, ...]
    one_off_seconds: float      # per worker process: start, kernel palette, kernel compile or disk-cache load
    bytes: float                # per scene directory
    bytes_pixel_share: float

    @property
    def seconds(self) -> float:
        return sum(s.seconds for s in self.stages)

    def seconds_of(self, stage_kind: str) -> float:
        return sum(s.seconds for s in self.stages if s.kind == stage_kind)


def _mean(values) -> float:
    values = list(values)
    return sum(values) / len(values)


def scene_seconds(measurement: Measurement) -> list[float]:
    """Each measured scene's steady-state seconds: how far apart they lie says how far to trust their mean (a
    tabletop scene of three packed items takes 2-3x one of a single item)."""
    return [sum(s.steady(measurement.clock).values()) for s in measurement.scenes]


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


def _shares(measurement: Measurement) -> tuple[dict[str, tuple[float, float]], float]:
    """Per stage (pixel share, sample share), and the pixel share of bytes, from the calibrated scene and its
    calibration steps. A step not taken is a ratio that stays 1, so its share cannot matter; it is 0 here."""
    base, steps, clock = measurement.calibrated, measurement.steps, measurement.clock
    if base is None:
        return {}, 0.0
    at_base = base.steady(clock)
    at = {name: step.steady(clock) for name, step in steps.items()}

    def grew(step: str, name: str, extent_of) -> float | None:
        if step not in steps:
            return None
        return growing_share(at_base[name], at[step].get(name, 0.0), extent_of(base.size), extent_of(steps[step].size))

    shares = {}
    for name in at_base:
        if kind(name) == "fixed":
            continue
        by_samples = grew("samples", name, lambda size: size.spp) if kind(name) == "per_sample" else None
        by_pixels = grew("pixels", name, lambda size: size.pixels)   # both parts grow with pixels
        sample = by_samples or 0.0
        if by_pixels is not None:   # the per-sample part grows with pixels too: it cannot be more than grew
            sample = min(sample, by_pixels) if by_samples is not None else 0.0
        shares[name] = (by_pixels - sample if by_pixels is not None else 0.0, sample)
    pixels = steps.get("pixels")
    bytes_share = growing_share(base.bytes, pixels.bytes, base.size.pixels, pixels.size.pixels) if pixels else 0.0
    return shares, bytes_share


def scene_cost(measurement: Measurement, target: Size) -> SceneCost:
    """The cost of a scene at `target`; at the measured size it is the measured means themselves."""
    measured = measurement.scenes[0].size
    by_pixels = target.pixels / measured.pixels
    by_samples = target.pixel_samples / measured.pixel_samples
    shares, bytes_share = _shares(measurement)
    stages = []
    for name, seconds in steady_seconds(measurement).items():
        pixel, sample = shares.get(name, (0.0, 0.0))
        scale = 1 - pixel - sample + pixel * by_pixels + sample * by_samples
        stages.append(StageCost(name, kind(name), seconds, pixel, sample, seconds * scale))
    mean_bytes = _mean(s.bytes for s in measurement.scenes)
    scaled_bytes = mean_bytes * (1 - bytes_share + bytes_share * by_pixels)
    return SceneCost(target, tuple(stages), one_off_seconds(measurement), scaled_bytes, bytes_share)


def weak_growth(cost: SceneCost, measurement: Measurement) -> list[str]:
    """A warning when stages are extrapolated far (beyond the calibration steps) on a small measured growth: at
    a tiny size a render is mostly per-pass overhead, and its growing shares are small differences of noisy
    times. Render always counts (it dominates at a recipe's own size); other stages from 10 % of the time."""
    measured = measurement.scenes[0].size
    total = sum(s.measured_seconds for s in cost.stages) or 1.0
    weak = [s for s in cost.stages if s.kind != "fixed" and s.pixel_share + s.sample_share < 0.5
            and extent(s.kind, cost.size) > 4 * extent(s.kind, measured)
            and (s.kind == "per_sample" or s.measured_seconds > 0.1 * total)]
    if not weak or not measurement.steps:
        return []
    grew = ", ".join(f"{s.name} {100 * (s.pixel_share + s.sample_share):.0f}%" for s in weak)
    return [f"at {measured.label()} little of the time grew with size ({grew}; scene {measurement.calibrated.index} "
            f"at {' and '.join(step.size.label() for step in measurement.steps.values())}), so the "
            f"{cost.size.label()} figures rest on small differences: measure at a larger --resolution or --spp"]
