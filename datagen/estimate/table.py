"""An estimate as a short aligned plain-text table, or as a JSON-ready dict."""
from __future__ import annotations

from dataclasses import asdict

from datagen.estimate.measurement import Measurement
from datagen.estimate.model import SceneCost, scene_seconds
from datagen.estimate.plan import Projection

ASSUMPTIONS = (
    "seconds per scene are the mean of the measured scenes after the worker's first, kernel compile and "
    "disk-cache loads taken out (Dr.Jit's kernel history)",
    "one-off per worker process: its start and first scene above a steady scene (process start, catalog, kernel "
    "palette, kernel compile or load) plus kernels made in its later scenes; paid again at each worker "
    "replacement",
    "fixed stages (sample, asset_load, physics, scene_build) do not change with resolution or spp; ground truth, "
    "denoise, camera noise, sensor depth and write grow with pixels; render grows with pixels x spp",
    "the shares of each stage that grow with pixels and with pixels x spp are measured on one scene rendered "
    "again with 4x the pixels and with 4x the spp; disk grows with pixels the same way",
)
CPU_ASSUMPTION = ("CPU: seconds are the worker's CPU seconds (all its threads), what a worker with its core to "
                  "itself takes, so other jobs during the measurement do not count (writing counts wall seconds: "
                  "it waits on the disk); a worker renders at the "
                  "measured rate of one worker with one renderer thread on one core; scenes per hour grow with "
                  "min(workers, cores), each worker slowed by workers / cores beyond that (fewer workers than "
                  "cores get more threads each in a real run: conservative there; workers sharing memory "
                  "bandwidth are not modelled)")
GPU_ASSUMPTION = ("GPU: seconds are wall seconds; one worker per GPU at the rate measured on this machine's GPU, "
                  "on a machine as busy as during the measurement")


def assumptions(gpu: bool) -> list[str]:
    return [*ASSUMPTIONS, GPU_ASSUMPTION if gpu else CPU_ASSUMPTION]


def duration(seconds: float) -> str:
    for unit, size in (("d", 86400), ("h", 3600), ("min", 60)):
        if seconds >= 2 * size:
            return f"{seconds / size:.1f} {unit}"
    return f"{seconds:.0f} s"


def hours(value: float) -> str:
    return f"{value:.0f}" if value >= 100 else f"{value:.3g}"


def size_text(count: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= size:
            return f"{count / size:.2f} {unit}"
    return f"{count:.0f} B"


def _row(values: list[str], widths: list[int]) -> str:
    return "  ".join(v.ljust(w) if k == 0 else v.rjust(w) for k, (v, w) in enumerate(zip(values, widths))).rstrip()


def text(recipe: str, measurement: Measurement, lines: list[tuple[SceneCost, Projection]], gpu: bool,
         scenes_per_worker: int, warnings: list[str]) -> str:
    first = lines[0][1]
    unit = "GPU" if gpu else "CPU"
    machine = f"{first.cores} GPU(s)" if gpu else f"{first.workers} worker(s) on {first.cores} core(s)"
    measured = measurement.scenes
    each = scene_seconds(measurement)
    how = (f"scene 0 as the worker's first, then scenes 0-{len(measured) - 1} at {measured[0].size.label()}"
           + (f", scene {measurement.calibrated.index} also at "
              + " and ".join(step.size.label() for step in measurement.steps.values()) if measurement.steps else "")
           + f"; 1 worker, {measurement.threads} thread(s){', one core' if measurement.pinned else ''}, "
             f"{measurement.variant}")
    clock = (f"CPU seconds (write: wall) of one worker (it had {100 * measurement.core_share:.0f}% of its core "
             f"while measured)"
             if measurement.clock == "cpu" else "wall seconds of one worker")
    head = ["size", "s/scene", "fixed", "per-pixel", "render", "one-off", "wall", f"{unit}-hours", "disk/scene",
            "disk"]
    rows = [[cost.size.label(), f"{cost.seconds:.2f}", f"{cost.seconds_of('fixed'):.2f}",
             f"{cost.seconds_of('per_pixel'):.2f}", f"{cost.seconds_of('per_sample'):.2f}",
             f"{cost.one_off_seconds:.1f}", duration(p.wall_seconds), hours(p.busy_hours), size_text(cost.bytes),
             size_text(p.disk_bytes)] for cost, p in lines]
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
    return "\n".join([
        f"{first.scenes} scenes of {recipe} on {machine}",
        f"measured: {how}",
        f"the measured scenes took {min(each):.1f}-{max(each):.1f} s each: more --measure narrows their mean",
        "",
        _row(head, widths),
        *(_row(r, widths) for r in rows),
        "",
        f"s/scene: {clock} in steady state; one-off: per worker process, again every "
        f"{scenes_per_worker} scenes; model: docs/scaling.md#datagen-estimate",
        *(f"warning: {w}" for w in warnings),
    ])


def as_json(recipe: str, measurement: Measurement, lines: list[tuple[SceneCost, Projection]], gpu: bool,
            scenes_per_worker: int, warnings: list[str]) -> dict:
    busy = "gpu_hours" if gpu else "cpu_hours"
    return {
        "recipe": recipe,
        "scenes": lines[0][1].scenes,
        "workers": lines[0][1].workers,
        "cores": None if gpu else lines[0][1].cores,
        "gpus": lines[0][1].cores if gpu else None,
        "scenes_per_worker": scenes_per_worker,
        "variant": measurement.variant,
        "measured": {
            "warmup": asdict(measurement.warmup),
            "scenes": [asdict(s) for s in measurement.scenes],
            "steps": {name: asdict(step) for name, step in measurement.steps.items()},
            "first_scene_wall_seconds": measurement.first_wall_seconds,
            "first_scene_seconds": measurement.first_seconds,
            "clock": measurement.clock,
            "core_share": measurement.core_share,
            "scene_seconds": scene_seconds(measurement),
            "threads": measurement.threads,
            "one_core": measurement.pinned,
        },
        "estimates": [{
            "resolution": [cost.size.width, cost.size.height],
            "spp": cost.size.spp,
            "seconds_per_scene": cost.seconds,
            "fixed_seconds": cost.seconds_of("fixed"),
            "per_pixel_seconds": cost.seconds_of("per_pixel"),
            "render_seconds": cost.seconds_of("per_sample"),
            "stages": {s.name: {"kind": s.kind, "measured_seconds": s.measured_seconds,
                                "pixel_share": s.pixel_share, "sample_share": s.sample_share,
                                "seconds": s.seconds} for s in cost.stages},
            "one_off_seconds_per_worker": cost.one_off_seconds,
            "worker_starts": p.worker_starts,
            "bytes_per_scene": cost.bytes,
            "bytes_pixel_share": cost.bytes_pixel_share,
            "wall_seconds": p.wall_seconds,
            busy: p.busy_hours,
            "scenes_per_hour": p.scenes_per_hour,
            "disk_bytes": p.disk_bytes,
        } for cost, p in lines],
        "warnings": warnings,
        "assumptions": assumptions(gpu),
    }
