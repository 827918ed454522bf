"""`datagen estimate` through the command line on tiny renders (smoke recipe, 32x24, 2 spp, 2 scenes): its
figures follow from the per-scene times it measured (N scenes on one worker = N steady scenes plus the worker's
starts; disk = measured bytes x N), the JSON holds its keys, the temp folder is gone afterwards, and bad
command lines get one line (the bad-input cases in tests/bad_input.py hold the others)."""
import json
import tempfile
from math import ceil, isclose

import pytest
import yaml
from click.testing import CliRunner

from datagen.cli.main import main

from helpers import ROOT

SMOKE = ROOT / "scenes" / "smoke.yaml"
SCENES = 7


@pytest.fixture
def own_tmp(tmp_path, monkeypatch):
    """A temp folder of the test's own, so that the estimate's scratch folder can be seen to go."""
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    return scratch


@pytest.fixture(scope="module")
def estimated(backend, tmp_path_factory):
    scratch = tmp_path_factory.mktemp("scratch")
    old, tempfile.tempdir = tempfile.tempdir, str(scratch)
    try:
        done = CliRunner().invoke(main, ["estimate", "--recipe", str(SMOKE), "--scenes", str(SCENES), "--workers", "1",
                                         "--resolution", "32x24", "--spp", "2", "--measure", "2", "--json"])
    finally:
        tempfile.tempdir = old
    assert done.exit_code == 0, done.output
    return json.loads(done.stdout), scratch


def cpu_and_compile(scene: dict) -> tuple[float, float]:
    """A scene's CPU seconds (writing: wall) without kernel making, and kernel making's CPU seconds (its stage's
    CPU share)."""
    wall, made = scene["seconds"], scene["compile_seconds"]
    cpu = {**scene["cpu_seconds"], "write": wall["write"]}
    making = sum(cpu[name] * min(1.0, made.get(name, 0.0) / wall[name]) for name in wall if wall[name] > 0)
    return sum(cpu.values()) - making, making


def test_json_has_its_keys(estimated):
    out, _ = estimated
    assert {"recipe", "scenes", "workers", "cores", "gpus", "scenes_per_worker", "variant", "measured", "estimates",
            "warnings", "assumptions"} <= set(out)
    assert {"warmup", "scenes", "steps", "first_scene_wall_seconds", "first_scene_seconds", "clock",
            "core_share", "threads", "one_core"} <= set(out["measured"])
    for line in out["estimates"]:
        assert {"resolution", "spp", "seconds_per_scene", "fixed_seconds", "per_pixel_seconds", "render_seconds",
                "stages", "one_off_seconds_per_worker", "bytes_per_scene", "wall_seconds", "cpu_hours",
                "scenes_per_hour", "disk_bytes"} <= set(line)
    assert [(e["resolution"], e["spp"]) for e in out["estimates"]] == [([32, 24], 2), ([96, 96], 8)]
    steps = out["measured"]["steps"]       # one measured scene again with 4x the pixels and with 4x the spp
    assert {name: step["size"] for name, step in steps.items()} == {
        "pixels": {"width": 64, "height": 48, "spp": 2}, "samples": {"width": 32, "height": 24, "spp": 8}}
    assert steps["pixels"]["index"] == steps["samples"]["index"] in (0, 1)
    assert {"pixel_share", "sample_share"} <= set(out["estimates"][1]["stages"]["render"])


def test_figures_follow_from_the_measured_scene_times(estimated):
    out, _ = estimated
    measured = out["measured"]
    scenes = measured["scenes"]         # scene 0 again and scene 1, after scene 0 as the worker's first
    assert measured["warmup"]["index"] == 0 and [s["index"] for s in scenes] == [0, 1]
    assert all(s["bytes"] > 0 for s in scenes) and scenes[0]["bytes"] == measured["warmup"]["bytes"]
    line = out["estimates"][0]
    steady = [cpu_and_compile(s) for s in scenes]
    seconds = sum(cpu for cpu, _ in steady) / len(steady)
    assert measured["clock"] == "cpu" and 0 < measured["core_share"] <= 1.05
    assert isclose(line["seconds_per_scene"], seconds)
    assert isclose(line["fixed_seconds"] + line["per_pixel_seconds"] + line["render_seconds"], seconds)
    first = measured["first_scene_seconds"]     # the worker's CPU seconds from its start to the warm-up's end
    assert first >= sum(measured["warmup"]["cpu_seconds"].values())
    one_off = first - steady[0][0] + sum(making for _, making in steady)   # scene 0 the first time and again
    assert isclose(line["one_off_seconds_per_worker"], max(0.0, one_off))
    starts = ceil(SCENES / out["scenes_per_worker"])
    assert isclose(line["wall_seconds"], SCENES * seconds + starts * line["one_off_seconds_per_worker"])
    assert isclose(line["cpu_hours"] * 3600, line["wall_seconds"])        # one worker: its wall time is the work
    mean_bytes = sum(s["bytes"] for s in scenes) / len(scenes)
    assert isclose(line["bytes_per_scene"], mean_bytes) and isclose(line["disk_bytes"], mean_bytes * SCENES)
    full = out["estimates"][1]                    # extrapolated: fixed stages as measured, the rest no smaller
    assert isclose(full["fixed_seconds"], line["fixed_seconds"])
    assert full["render_seconds"] >= line["render_seconds"] and full["bytes_per_scene"] >= line["bytes_per_scene"]


def test_the_scratch_folder_is_removed(estimated):
    _, scratch = estimated
    assert list(scratch.iterdir()) == []


def test_text_table_at_the_recipes_own_size(backend, tmp_path, own_tmp):
    recipe = yaml.safe_load(SMOKE.read_text())
    recipe["camera"]["resolution"], recipe["render"]["spp"] = [32, 24], 2
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(recipe))
    done = CliRunner().invoke(main, ["estimate", "--recipe", str(path), "--scenes", "40", "--workers", "4",
                                     "--measure", "2"])
    assert done.exit_code == 0, done.output
    lines = done.stdout.splitlines()
    assert lines[0] == f"40 scenes of {path} on 4 worker(s) on {lines[0].split(' on ')[-1]}"
    head = next(k for k, line in enumerate(lines) if line.startswith("size"))
    assert lines[head + 1].startswith("32x24, 2 spp") and lines[head + 2] == ""   # one size: no extrapolation
    assert "also at" not in lines[1]
    assert list(own_tmp.iterdir()) == []


@pytest.mark.parametrize("args,names", [
    (["--scenes", "0"], ["--scenes"]),
    (["--scenes", "3", "--workers", "2", "--gpus", "1"], ["--workers", "--gpus"]),
    (["--scenes", "3", "--recipe", "no-such-recipe.yaml"], ["no-such-recipe.yaml"]),
])
def test_bad_command_lines_get_one_line(args, names):
    done = CliRunner().invoke(main, ["estimate", *args])
    assert done.exit_code != 0
    errors = [line for line in done.stderr.splitlines() if line.startswith("Error")]
    assert len(errors) == 1 and all(name in errors[0] for name in names), done.output


def test_gpus_without_a_gpu_is_refused_in_one_line(backend):
    if backend.variant.startswith("cuda"):
        pytest.skip("this machine has a GPU: --gpus measures on it")
    done = CliRunner().invoke(main, ["estimate", "--recipe", str(SMOKE), "--scenes", "3", "--gpus", "2"])
    assert done.exit_code != 0
    errors = [line for line in done.stderr.splitlines() if line.startswith("Error")]
    assert len(errors) == 1 and "--gpus needs a GPU" in errors[0], done.output
