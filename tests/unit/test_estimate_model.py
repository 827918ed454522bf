"""`datagen estimate`'s arithmetic on made-up measurements: the split into fixed, per-pixel and per-sample time,
the extrapolation to another size, the one-off per worker, the projection onto N scenes and W workers, and the
table. No rendering (tests/e2e/test_estimate.py runs the command)."""
from dataclasses import replace
from math import ceil, isclose

import pytest

from datagen.estimate.measurement import Measurement, SceneTiming, Size, calibration_steps
from datagen.estimate.model import growing_share, kind, one_off_seconds, scene_cost, weak_growth
from datagen.estimate.plan import project
from datagen.estimate.table import text

SMALL = Size(32, 24, 2)
STEPS = {"pixels": Size(64, 48, 2), "samples": Size(32, 24, 8)}
FULL = Size(640, 480, 64)


def render_law(size):
    return 0.05 + 1e-4 * size.pixels + 2e-4 * size.pixel_samples


def timing(index, size, render_scale=1.0, compile_render=0.0, core_share=1.0):
    """A scene whose stages follow exact laws in CPU seconds: render 0.05 + 1e-4 per pixel + 2e-4 per
    pixel-sample, ground truth 0.01 + 1e-5 per pixel, physics 0.3; bytes 1000 + 3 per pixel. With a core share
    below 1 the wall seconds are longer (the worker waited for its core); compile_render is kernel making on top
    of render."""
    cpu = {"physics": 0.3, "render": render_scale * render_law(size) + compile_render * core_share,
           "ground_truth": 0.01 + 1e-5 * size.pixels}
    wall = {name: seconds / core_share for name, seconds in cpu.items()}
    return SceneTiming(index, size, wall, cpu, {"render": compile_render} if compile_render else {},
                       1000 + 3 * size.pixels, process_cpu_seconds=0.0)


def measurement(steps=STEPS, first_seconds=9.0, core_share=1.0):
    warmup = replace(timing(0, SMALL, compile_render=4.0, core_share=core_share), process_cpu_seconds=first_seconds)
    scenes = tuple(timing(index, SMALL, core_share=core_share) for index in range(3))
    at = {name: timing(2, size, compile_render=2.0, core_share=core_share) for name, size in steps.items()}
    return Measurement(warmup, scenes, 2 * first_seconds, at, "llvm_ad_spectral", 1, True, "cpu")


def test_stage_kinds():
    assert [kind(s) for s in ("physics", "scene_build", "render", "ground_truth", "write", "denoise", "new_stage")] \
        == ["fixed", "fixed", "per_sample", "per_pixel", "per_pixel", "per_pixel", "per_pixel"]


def test_growing_share_of_a_linear_law_and_its_clamps():
    assert isclose(growing_share(1 + 2 * 10, 1 + 2 * 40, 10, 40), 20 / 21)
    assert growing_share(1.0, 0.9, 10, 40) == 0.0       # looked as if it shrank
    assert growing_share(1.0, 9.0, 10, 40) == 1.0       # grew faster than in proportion
    assert growing_share(1.0, 2.0, 10, 10) == 0.0       # no step: nothing to measure


def test_calibration_steps_follow_what_was_overridden():
    assert calibration_steps(FULL, FULL) == {}
    assert calibration_steps(SMALL, FULL) == STEPS
    assert calibration_steps(Size(640, 480, 4), FULL) == {"samples": Size(640, 480, 16)}
    assert calibration_steps(Size(320, 240, 64), FULL) == {"pixels": Size(640, 480, 64)}


def test_at_the_measured_size_the_cost_is_the_steady_mean_without_compile():
    cost = scene_cost(measurement(), SMALL)
    steady = timing(1, SMALL)
    assert isclose(cost.seconds, sum(steady.seconds.values()))
    assert isclose(cost.seconds_of("fixed"), 0.3) and isclose(cost.bytes, steady.bytes)


def test_extrapolation_follows_the_laws_exactly():
    cost = scene_cost(measurement(), FULL)
    assert isclose(cost.seconds_of("fixed"), 0.3)
    assert isclose(cost.seconds_of("per_sample"), render_law(FULL))   # compile taken out of the steps
    assert isclose(cost.seconds_of("per_pixel"), 0.01 + 1e-5 * FULL.pixels)
    assert isclose(cost.bytes, 1000 + 3 * FULL.pixels)
    assert weak_growth(cost, measurement()) == []


@pytest.mark.parametrize("target,steps", [(Size(640, 480, 2), ["pixels"]), (Size(32, 24, 64), ["samples"])])
def test_one_step_is_enough_when_only_one_of_size_and_spp_changes(target, steps):
    m = measurement(steps={name: STEPS[name] for name in steps})
    assert isclose(scene_cost(m, target).seconds_of("per_sample"), render_law(target))
    assert isclose(scene_cost(m, target).seconds_of("per_pixel"), 0.01 + 1e-5 * target.pixels)


def test_render_cannot_grow_more_with_samples_than_with_pixels():
    """Its per-sample part grows with pixels too. When 4x the spp grew render more than 4x the pixels did (cache
    effects, noise), the sample share is what the pixel step grew."""
    m = measurement()
    step = m.steps["samples"]
    fast = {**step.cpu_seconds, "render": 4 * m.scenes[2].cpu_seconds["render"]}   # all of it grew with spp
    m = replace(m, steps={**m.steps, "samples": replace(step, seconds=fast, cpu_seconds=fast, compile_seconds={})})
    render = next(s for s in scene_cost(m, FULL).stages if s.name == "render")
    by_pixels = growing_share(m.scenes[2].cpu_seconds["render"], m.steps["pixels"].steady("cpu")["render"],
                              SMALL.pixels, STEPS["pixels"].pixels)
    assert render.pixel_share == 0.0 and isclose(render.sample_share, by_pixels)


def test_a_per_pixel_stage_does_not_grow_with_spp():
    """Ground truth took 100x as long at 4x the spp (noise, say): it still scales with pixels alone."""
    m = measurement()
    step = m.steps["samples"]
    slow = {**step.cpu_seconds, "ground_truth": 100 * step.cpu_seconds["ground_truth"]}
    m = replace(m, steps={**m.steps, "samples": replace(step, seconds=slow, cpu_seconds=slow)})
    assert isclose(scene_cost(m, FULL).seconds_of("per_pixel"), 0.01 + 1e-5 * FULL.pixels)


def test_the_growing_share_scales_the_mean_of_scenes_that_differ():
    """Scenes heavier than the calibrated one scale by the same share: the mean render doubles, so does its
    extrapolation."""
    m = measurement()
    heavy = replace(m, scenes=(m.scenes[0], timing(1, SMALL, render_scale=4.0), m.scenes[2]))
    assert isclose(scene_cost(heavy, FULL).seconds_of("per_sample"), 2 * scene_cost(m, FULL).seconds_of("per_sample"))


def test_writing_counts_wall_seconds_on_the_cpu_clock():
    """fsync waits use no CPU, yet a worker spends them."""
    scene = SceneTiming(0, SMALL, {"physics": 1.0, "write": 0.8}, {"physics": 0.5, "write": 0.1}, {}, 10, 0.0)
    assert scene.steady("cpu") == {"physics": 0.5, "write": 0.8}


def test_one_off_is_the_first_scenes_extra_cpu_time():
    m = measurement(first_seconds=9.0)
    assert isclose(one_off_seconds(m), 9.0 - sum(m.scenes[0].steady("cpu").values()))
    made = replace(m, scenes=(m.scenes[0], timing(1, SMALL, compile_render=1.5), m.scenes[2]))   # a second kernel
    assert isclose(one_off_seconds(made), one_off_seconds(m) + 1.5)
    assert one_off_seconds(measurement(first_seconds=0.1)) == 0.0


def test_cpu_seconds_count_and_a_busy_machine_does_not():
    """The worker had a third of its core: wall seconds tripled, CPU seconds (and the estimate) did not; kernel
    making is taken out in CPU seconds by its stage's core share."""
    idle, busy = measurement(), measurement(core_share=1 / 3)
    assert isclose(busy.core_share, 1 / 3)
    for size in (SMALL, FULL):
        assert isclose(scene_cost(busy, size).seconds, scene_cost(idle, size).seconds)
    assert isclose(busy.warmup.compile_total("cpu"), 4.0 / 3) and isclose(busy.warmup.compile_total("wall"), 4.0)
    wall = replace(busy, clock="wall")       # on a GPU the wall seconds count
    assert isclose(scene_cost(wall, SMALL).seconds, 3 * scene_cost(idle, SMALL).seconds)


def test_a_weak_growth_is_warned_about():
    m = measurement()
    same = m.scenes[2]   # scene 2 took as long at both steps: nothing grew
    flat = replace(m, steps={name: replace(same, size=size) for name, size in STEPS.items()})
    warnings = weak_growth(scene_cost(flat, FULL), flat)
    assert len(warnings) == 1 and "render 0%" in warnings[0] and "--resolution" in warnings[0]


@pytest.mark.parametrize("scenes,workers,cores", [(7, 1, 2), (100, 2, 2), (100, 4, 2), (3, 8, 2), (1000, 3, 4)])
def test_projection(scenes, workers, cores):
    cost = scene_cost(measurement(), SMALL)
    p = project(cost, scenes, workers, cores, scenes_per_worker=10)
    used = min(workers, scenes)
    busiest = ceil(scenes / used)
    assert p.workers == used
    assert isclose(p.wall_seconds, (busiest * cost.seconds + ceil(busiest / 10) * cost.one_off_seconds)
                   * max(1, used / cores))
    assert p.worker_starts >= ceil(scenes / 10) and p.worker_starts <= ceil(scenes / 10) + used
    assert isclose(p.busy_hours, (scenes * cost.seconds + p.worker_starts * cost.one_off_seconds) / 3600)
    assert isclose(p.disk_bytes, scenes * cost.bytes)


def test_one_worker_takes_n_times_a_scene_plus_its_starts():
    cost = scene_cost(measurement(), SMALL)
    p = project(cost, 120, 1, 2, scenes_per_worker=50)
    assert isclose(p.wall_seconds, 120 * cost.seconds + 3 * cost.one_off_seconds)
    assert isclose(p.busy_hours * 3600, p.wall_seconds)


def test_the_table_is_aligned_and_has_a_line_per_size():
    m = measurement()
    lines = [(c, project(c, 1000, 2, 2, 50)) for c in (scene_cost(m, SMALL), scene_cost(m, FULL))]
    out = text("scenes/tote.yaml", m, lines, gpu=False, scenes_per_worker=50, warnings=[]).splitlines()
    head = next(k for k, line in enumerate(out) if line.startswith("size"))
    rows = out[head:head + 3]
    assert rows[1].startswith("32x24, 2 spp") and rows[2].startswith("640x480, 64 spp")
    assert len({len(r) for r in rows}) == 1                      # right-aligned columns end together
    assert "CPU-hours" in rows[0] and "1000 scenes of scenes/tote.yaml on 2 worker(s) on 2 core(s)" in out[0]
