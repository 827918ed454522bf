"""Parallel and sharded generation on tiny renders (smoke recipe, 32x32, 2 spp): the worker count and the shards
never change a byte, every scene is made once, run logs and `datagen report` account for each scene, and a run
killed with its whole process group resumes cleanly."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from datagen.cli.main import main
from datagen.recipe.models import load_recipe
from datagen.run import pipeline
from datagen.run.local import parse_shard, run_local, shard_indices
from datagen.scene_dir.imageio import read_png
from datagen.scene_dir.writer import scene_dir

from helpers import ROOT

SMOKE = ROOT / "scenes" / "smoke.yaml"
TINY = ["--recipe", str(SMOKE), "--spp", "2", "--resolution", "32x32", "--no-progress"]


def tiny():
    return load_recipe(SMOKE).with_overrides(spp=2, resolution=(32, 32))


def files(out: Path) -> dict[str, bytes]:
    """Every file of a dataset but its run logs (hosts, pids and times live there)."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.relative_to(out).parts[0] != "runs"}


def records(out: Path) -> list[dict]:
    return [json.loads(line) for path in sorted((out / "runs").glob("*.jsonl"))
            for line in path.read_text().splitlines()]


def scene_names(out: Path) -> list[str]:
    return sorted(p.name for p in (out / "scenes").iterdir())


def test_shards_partition_the_indices():
    assert parse_shard("1/3") == (1, 3)
    for bad in ("3/3", "-1/2", "1/0", "a/b", "1", "1/2/3"):
        with pytest.raises(ValueError, match="k/K"):
            parse_shard(bad)
    parts = [shard_indices(10, (k, 3)) for k in range(3)]
    assert sorted(i for p in parts for i in p) == list(range(10))
    assert parts[1] == [1, 4, 7]
    assert shard_indices(4, None) == [0, 1, 2, 3]


def test_bad_shard_fails_before_any_work(tmp_path):
    done = CliRunner().invoke(main, ["render", *TINY, "--scenes", "4", "--out", str(tmp_path / "o"), "--shard", "2/2"])
    assert done.exit_code == 2
    assert "--shard" in done.output and "0 <= k < K" in done.output
    assert not (tmp_path / "o").exists()


def test_two_workers_write_the_same_bytes_as_one(backend, catalog, tmp_path):
    one = run_local(tiny(), catalog, 3, range(3), tmp_path / "one", {}, progress=False)
    two = run_local(tiny(), catalog, 3, range(3), tmp_path / "two", {}, progress=False, workers=2,
                    scenes_per_worker=1, variant=backend.variant)
    assert all(o.ok and not o.skipped for o in one + two), [o.error for o in one + two]
    assert files(tmp_path / "one") == files(tmp_path / "two")
    assert len(files(tmp_path / "one")) > 3 * 5
    assert {o.worker for o in one} == {os.getpid()}
    assert len({o.worker for o in two}) == 3 and os.getpid() not in {o.worker for o in two}   # recycled each scene
    start = records(tmp_path / "two")[0]
    assert start["event"] == "start" and start["workers"] == 2


def test_shards_then_everything_make_each_scene_once_and_report_it(backend, tmp_path):
    out, n = tmp_path / "out", 4
    runner = CliRunner()
    for args in (["--shard", "0/2"], ["--shard", "1/2"], ["--workers", "2"]):
        done = runner.invoke(main, ["render", *TINY, "--scenes", str(n), "--out", str(out), "--seed", "7", *args])
        assert done.exit_code == 0, done.output
    assert "0 scene(s) written" in done.output and f"{n} already complete" in done.output
    assert scene_names(out) == [f"{i:06d}" for i in range(n)]
    scenes = [r for r in records(out) if r["event"] == "scene"]
    assert sorted(r["index"] for r in scenes) == list(range(n))   # the last run rendered nothing
    assert {r["outcome"] for r in scenes} == {"ok"}
    for r in scenes:
        assert r["worker"] > 0 and r["attempts"] >= 1 and r["peak_rss_mb"] > 50 and r["error"] is None
        assert {"sample", "physics", "scene_build", "render", "ground_truth", "write"} <= set(r["seconds"])
    starts = [r for r in records(out) if r["event"] == "start"]
    assert [s["shard"] for s in starts] == ["0/2", "1/2", None]
    assert {"recipe", "recipe_hash", "seed", "variant", "workers"} <= set(starts[0])

    summary = json.loads(runner.invoke(main, ["report", str(out), "--json"]).output)
    assert (summary["runs"], summary["done"], summary["failed"], summary["skipped"]) == (3, n, 0, n)
    assert summary["scenes_per_hour"] > 0 and summary["peak_rss_mb"] > 50
    assert abs(sum(s["share"] for s in summary["stages"].values()) - 1) < 1e-9
    text = runner.invoke(main, ["report", str(out)]).output
    assert f"{n} done, 0 failed, {n} skipped" in text and "render" in text and "scenes per hour" in text


def test_report_lists_failed_scenes_with_their_reason(backend, catalog, tmp_path, monkeypatch):
    def unstable(spec, physics, catalog):
        if spec.scene_index == 1:
            raise RuntimeError("objects left the tote")
        return settle(spec, physics, catalog)

    settle = pipeline.settle
    monkeypatch.setattr(pipeline, "settle", unstable)
    outcomes = run_local(tiny(), catalog, 0, [0, 1], tmp_path, {}, progress=False)
    assert [o.status for o in outcomes] == ["ok", "failed"]
    text = CliRunner().invoke(main, ["report", str(tmp_path)]).output
    assert "1 done, 1 failed, 0 skipped" in text
    assert f"failed scene 1 ({tiny().max_attempts} attempts): attempt 0: RuntimeError: objects left the tote" in text


def test_report_counts_a_killed_run_to_its_last_line_and_forgives_scenes_done_later(tmp_path):
    runs = tmp_path / "runs"
    runs.mkdir()
    scene = {"event": "scene", "attempts": 1, "seconds": {"render": 3.0, "physics": 1.0}, "peak_rss_mb": 300.0}
    (runs / "a.jsonl").write_text("\n".join(json.dumps(r) for r in [
        {"event": "start", "time": 100.0, "scenes": 3, "todo": 3},
        {**scene, "time": 110.0, "index": 0, "outcome": "ok"},
        {**scene, "time": 130.0, "index": 1, "outcome": "failed", "error": "boom"},
        {**scene, "time": 136.0, "index": 2, "outcome": "failed", "error": "bang"}]) + '\n{"event": "sce')
    (runs / "b.jsonl").write_text("\n".join(json.dumps(r) for r in [
        {"event": "start", "time": 200.0, "scenes": 3, "todo": 2},
        {**scene, "time": 210.0, "index": 1, "outcome": "ok", "peak_rss_mb": 500.0},
        {**scene, "time": 214.0, "index": 2, "outcome": "failed", "error": "bang again"},
        {"event": "end", "time": 220.0}]) + "\n")
    summary = json.loads(CliRunner().invoke(main, ["report", str(tmp_path), "--json"]).output)
    assert (summary["done"], summary["failed"], summary["skipped"]) == (2, 1, 1)
    assert summary["wall_seconds"] == pytest.approx(36 + 20)
    assert summary["scenes_per_hour"] == pytest.approx(2 * 3600 / 56)
    assert summary["stages"]["render"] == {"mean_seconds": 3.0, "share": 0.75}
    assert summary["peak_rss_mb"] == 500.0
    assert summary["failures"] == [{"index": 2, "attempts": 1, "error": "bang again"}]


def test_killed_process_group_resumes_with_each_scene_once(tmp_path):
    n = 6
    cmd = [sys.executable, "-m", "datagen.cli", "render", *TINY, "--scenes", str(n), "--out", str(tmp_path),
           "--seed", "2", "--workers", "2"]
    # its own process group, killed whole below (the workers leave it, and die with their parent)
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 60
    scenes = tmp_path / "scenes"
    while time.time() < deadline and proc.poll() is None and not any(
            p.name[0] != "." for p in (scenes.iterdir() if scenes.is_dir() else [])):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    first = [name for name in scene_names(tmp_path) if not name.startswith(".")]
    assert first and len(first) < n, first
    kept = {name: (scenes / name / "scene.json").stat().st_mtime_ns for name in first}
    (scenes / f".tmp-{n - 1:06d}-{proc.pid}-deadbeef").mkdir(exist_ok=True)   # what a kill mid-write leaves
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert scene_names(tmp_path) == [f"{i:06d}" for i in range(n)]   # no .tmp-* left, no gaps
    assert all((scene_dir(tmp_path, i) / "scene.json").is_file() for i in range(n))
    assert {name: (scenes / name / "scene.json").stat().st_mtime_ns for name in first} == kept   # not redone
    assert f"{n - len(first)} scene(s) written" in done.stdout


def test_a_killed_writers_temp_dir_is_removed_even_while_it_is_a_zombie(tmp_path):
    """A worker killed with its parent lingers as an unreaped zombie (a live pid) until init reaps it; its temp dir
    must still count as stale. A live writer's temp dir must be kept."""
    from datagen.scene_dir.writer import remove_stale_temps

    scenes = tmp_path / "scenes"
    scenes.mkdir()
    # the temp dir carries its writer's pid, as write_scene names it
    script = ("import os, sys, time; from pathlib import Path; from datagen.durable import claimed_dir\n"
              "tmp = Path(sys.argv[1]) / f'.tmp-000007-{os.getpid()}-cafef00d'\n"
              "with claimed_dir(tmp):\n    print('held', flush=True); time.sleep(600)\n")
    proc = subprocess.Popen([sys.executable, "-c", script, str(scenes)], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        assert remove_stale_temps(tmp_path) == 0                       # live writer: kept
        assert [p.name for p in scenes.iterdir()] == [f".tmp-000007-{proc.pid}-cafef00d"]
        os.kill(proc.pid, signal.SIGKILL)
        deadline = time.time() + 10
        while Path(f"/proc/{proc.pid}").exists() and time.time() < deadline:
            if Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z":
                break   # a zombie: not reaped, since nobody has called wait() yet
            time.sleep(0.01)
        assert remove_stale_temps(tmp_path) == 1
        assert list(scenes.iterdir()) == []
    finally:
        proc.kill()
        proc.wait()


@pytest.fixture(scope="module")
def ray_here(backend):
    """Ray started on this machine (2 CPUs), once for the Ray tests; a run finds it and leaves it running."""
    from datagen.run.ray_executor import RayOptions, _connect, ray_available

    if not ray_available():
        pytest.skip("ray is not installed (pip install 'datagen[ray]')")
    import ray

    started = _connect(RayOptions(num_cpus=2))
    yield RayOptions()
    if started:
        ray.shutdown()


def test_ray_writes_the_same_bytes_as_the_pool_to_a_path_and_to_a_url(backend, catalog, ray_here, tmp_path):
    pool = run_local(tiny(), catalog, 4, range(3), tmp_path / "pool", {}, progress=False, workers=2,
                     variant=backend.variant)
    on_ray = run_local(tiny(), catalog, 4, range(3), tmp_path / "ray", {}, progress=False, ray=ray_here,
                       variant=backend.variant)
    # a URL (fsspec): the first run makes 0 and 2, the second only 1, each scene uploaded once
    url = (tmp_path / "url").as_uri()
    first = run_local(tiny(), catalog, 4, [0, 2], url, {}, progress=False, ray=ray_here, variant=backend.variant)
    second = run_local(tiny(), catalog, 4, range(3), url, {}, progress=False, ray=ray_here, variant=backend.variant)
    assert all(o.ok and not o.skipped for o in pool + on_ray + first + second)
    assert sorted(o.index for o in second) == [1]
    assert files(tmp_path / "ray") == files(tmp_path / "pool") == files(tmp_path / "url")
    assert all(o.worker not in (None, os.getpid()) and o.host for o in on_ray)
    starts = [r for r in records(tmp_path / "url") if r["event"] == "start"]
    assert [r["executor"] for r in starts] == ["ray", "ray"] and [r["todo"] for r in starts] == [2, 1]
    assert all("upload" in o.seconds for o in first + second)


def test_ray_options_are_checked_before_any_work(tmp_path):
    runner = CliRunner()
    done = runner.invoke(main, ["render", *TINY, "--scenes", "1", "--out", str(tmp_path / "o"),
                                "--ray-address", "auto"])
    assert done.exit_code == 2 and "--ray-address needs --executor ray" in done.output
    done = runner.invoke(main, ["render", *TINY, "--scenes", "1", "--out", str(tmp_path / "o"), "--executor", "ray",
                                "--workers", "2"])
    assert done.exit_code == 2 and "--workers is for --executor local" in done.output
    assert not (tmp_path / "o").exists()


def test_ctrl_c_with_one_worker_finishes_the_scene_in_flight_instead_of_writing_a_partial_render(backend, catalog,
                                                                                                  tmp_path):
    """A terminal's Ctrl-C goes to the whole foreground process group. Mitsuba catches SIGINT and returns the image
    rendered so far; the command line's worker leaves the group, so the scene in flight is finished whole."""
    args = ["--recipe", str(SMOKE), "--spp", "64", "--resolution", "96x96", "--no-progress", "--seed", "6"]
    cmd = [sys.executable, "-m", "datagen.cli", "render", *args, "--scenes", "4", "--out", str(tmp_path / "cut"),
           "--workers", "1"]
    # as from a terminal: a non-interactive shell starting this suite in the background (make test &) hands it
    # SIGINT ignored, which the command would inherit and keep (nohup's behaviour, right for a user who asked)
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 120
    while not scene_dir(tmp_path / "cut", 0).exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.02)
    time.sleep(0.3)                                   # scene 1 is rendering now
    os.killpg(proc.pid, signal.SIGINT)
    output = proc.communicate(timeout=120)[0]
    assert proc.returncode != 0 and "interrupted" in output, output
    made = scene_names(tmp_path / "cut")
    assert made and all(not n.startswith(".") for n in made) and len(made) < 4, made
    recipe = load_recipe(SMOKE).with_overrides(spp=64, resolution=(96, 96))
    indices = [int(n) for n in made]
    run_local(recipe, catalog, 6, indices, tmp_path / "whole", {}, progress=False)
    for n in made:   # the same image as an uninterrupted render of the same scene
        rel = Path("scenes") / n / "cam0" / "rgb.png"
        cut, whole = (read_png(tmp_path / d / rel).astype(int) for d in ("cut", "whole"))
        # denoised, so the same bytes on any thread count (render/loop.py); a render cut short differs by many
        # levels in most pixels
        differ = np.abs(cut - whole).max(axis=-1)
        assert differ.max() == 0, (n, differ.max(), (differ > 0).mean())


def test_ray_reruns_a_scene_whose_worker_process_was_killed(backend, catalog, ray_here, tmp_path):
    """Ray's per-task retries: SIGKILL the worker process while it renders; the task runs again elsewhere, the
    killed attempt's temp dir is removed, and the scenes match a pool run byte for byte."""
    import threading

    recipe = load_recipe(SMOKE).with_overrides(spp=32, resolution=(64, 64))
    killed = []

    def kill_a_rendering_worker() -> None:
        deadline = time.time() + 60
        while not killed and time.time() < deadline:
            for proc in Path("/proc").iterdir():
                try:
                    title = (proc / "cmdline").read_bytes()
                except OSError:
                    continue
                if title.startswith(b"ray::_ray_scene"):   # Ray names a worker after the task it runs: mid-scene
                    os.kill(int(proc.name), signal.SIGKILL)
                    killed.append(int(proc.name))
                    return
            time.sleep(0.02)

    killer = threading.Thread(target=kill_a_rendering_worker)
    killer.start()
    on_ray = run_local(recipe, catalog, 8, range(2), tmp_path / "ray", {}, progress=False, ray=ray_here,
                       variant=backend.variant)
    killer.join()
    assert killed, "no Ray worker was seen rendering"
    assert all(o.ok for o in on_ray), [o.error for o in on_ray]
    assert killed[0] not in {o.worker for o in on_ray}
    pool = run_local(recipe, catalog, 8, range(2), tmp_path / "pool", {}, progress=False, workers=2,
                     variant=backend.variant)
    assert all(o.ok for o in pool)
    assert scene_names(tmp_path / "ray") == ["000000", "000001"]   # no temp dir left by the killed attempt
    assert files(tmp_path / "ray") == files(tmp_path / "pool")
